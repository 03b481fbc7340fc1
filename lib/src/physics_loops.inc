/* physics_loops.inc: the density and force loops, included by physics.c once per dimension
 * with DIM defined (2 or 3) and PHYS_FN(name) naming the specialisation.
 *
 * Each particle first gathers its neighbours within the support from the adjacent cells
 * into a per-thread buffer with a branch-free compaction (the candidate test is taken for
 * about one candidate in six, so a branch there mispredicts often), then runs the pair
 * physics over that short list in cell order. The list lives only while particle i is
 * processed. The density pass also records which candidates passed as a bit mask
 * (PHYS_MASK_WORDS 64-bit words per particle); the force pass, at the same positions and
 * with the same support, reads the neighbours from those bits instead of testing every
 * candidate again. Both select the same neighbours in the same order, so the results are
 * those of the full test, bit for bit. */

typedef struct PHYS_FN(nbuf) {
    size_t cap;
    uint32_t *idx;
    uint32_t *pos; /* candidate position of each neighbour (density pass) */
    double *r2;
    double *dx; /* DIM per neighbour */
} PHYS_FN(nbuf);

static int PHYS_FN(nbuf_fit)(PHYS_FN(nbuf) * b, size_t need)
{
    if (need <= b->cap)
        return 1;
    size_t cap = need + need / 2 + 64;
    uint32_t *idx = realloc(b->idx, cap * sizeof *idx);
    if (idx)
        b->idx = idx;
    uint32_t *pos = realloc(b->pos, cap * sizeof *pos);
    if (pos)
        b->pos = pos;
    double *r2 = realloc(b->r2, cap * sizeof *r2);
    if (r2)
        b->r2 = r2;
    double *dx = realloc(b->dx, cap * DIM * sizeof *dx);
    if (dx)
        b->dx = dx;
    if (!idx || !pos || !r2 || !dx)
        return 0;
    b->cap = cap;
    return 1;
}

/* The force pass's neighbours j != i of particle i with r^2 < s2, in range order, with their
 * separation vectors. Returns the count. */
static inline size_t PHYS_FN(gather)(const double *SPH_RESTRICT x, uint32_t i, const uint32_t *rb,
                                     const uint32_t *re, int nr, double s2, PHYS_FN(nbuf) * b)
{
    const double *xi = x + (size_t)i * DIM;
    const double x0 = xi[0], x1 = xi[1], x2 = DIM == 3 ? xi[DIM - 1] : 0.0;
    uint32_t *SPH_RESTRICT idx = b->idx;
    double *SPH_RESTRICT r2o = b->r2, *SPH_RESTRICT dxo = b->dx;
    size_t n = 0;
    for (int r = 0; r < nr; r++)
        for (uint32_t j = rb[r]; j < re[r]; j++) {
            const double *xj = x + (size_t)j * DIM;
            double d0 = x0 - xj[0], d1 = x1 - xj[1], d2 = DIM == 3 ? x2 - xj[DIM - 1] : 0.0;
            double r2 = d0 * d0 + d1 * d1;
            if (DIM == 3)
                r2 += d2 * d2;
            idx[n] = j;
            r2o[n] = r2;
            dxo[n * DIM] = d0;
            dxo[n * DIM + 1] = d1;
            if (DIM == 3)
                dxo[n * DIM + DIM - 1] = d2;
            n += (size_t)((r2 < s2) & (j != i));
        }
    return n;
}

/* The density pass's neighbours of i with r^2 < s2, self included, and, when mk is not NULL,
 * the bit mask of the candidates that passed, in candidate order (the caller checks that the
 * candidates fit PHYS_MASK_BITS). The candidate positions are compacted like the indices,
 * so the mask costs a few operations per neighbour, not per candidate. */
static inline size_t PHYS_FN(gather_density)(const double *SPH_RESTRICT x, uint32_t i,
                                             const uint32_t *rb, const uint32_t *re, int nr,
                                             double s2, PHYS_FN(nbuf) * b, uint64_t *mk)
{
    const double *xi = x + (size_t)i * DIM;
    const double x0 = xi[0], x1 = xi[1], x2 = DIM == 3 ? xi[DIM - 1] : 0.0;
    uint32_t *SPH_RESTRICT idx = b->idx, *SPH_RESTRICT pos = b->pos;
    double *SPH_RESTRICT r2o = b->r2;
    size_t n = 0;
    uint32_t q = 0;
    for (int r = 0; r < nr; r++)
        for (uint32_t j = rb[r]; j < re[r]; j++, q++) {
            const double *xj = x + (size_t)j * DIM;
            double d0 = x0 - xj[0], d1 = x1 - xj[1], d2 = DIM == 3 ? x2 - xj[DIM - 1] : 0.0;
            double r2 = d0 * d0 + d1 * d1;
            if (DIM == 3)
                r2 += d2 * d2;
            idx[n] = j;
            pos[n] = q;
            r2o[n] = r2;
            n += (size_t)(r2 < s2);
        }
    if (mk) {
        for (int w = 0; w < PHYS_MASK_WORDS; w++)
            mk[w] = 0;
        for (size_t k = 0; k < n; k++)
            mk[pos[k] >> 6] |= (uint64_t)1 << (pos[k] & 63u);
    }
    return n;
}

/* The force pass's neighbours of i from the density pass's mask: the same list gather()
 * makes, without the distance test of every candidate. */
static inline size_t PHYS_FN(gather_mask)(const double *SPH_RESTRICT x, uint32_t i,
                                          const uint32_t *rb, const uint32_t *re, int nr,
                                          const uint64_t *mask, PHYS_FN(nbuf) * b)
{
    const double *xi = x + (size_t)i * DIM;
    uint32_t *SPH_RESTRICT idx = b->idx;
    double *SPH_RESTRICT r2o = b->r2, *SPH_RESTRICT dxo = b->dx;
    size_t n = 0;
    int r = 0;
    uint32_t first = 0; /* candidate position of range r's first particle */
    for (int w = 0; w < PHYS_MASK_WORDS; w++) {
        uint64_t bits = mask[w];
        while (bits) {
            uint32_t pos = (uint32_t)w * 64u + (uint32_t)__builtin_ctzll(bits);
            bits &= bits - 1;
            while (pos >= first + (re[r] - rb[r])) {
                first += re[r] - rb[r];
                r++;
            }
            uint32_t j = rb[r] + (pos - first);
            if (j == i)
                continue;
            const double *xj = x + (size_t)j * DIM;
            double r2 = 0.0;
            for (int k = 0; k < DIM; k++) {
                double d = xi[k] - xj[k];
                dxo[n * DIM + k] = d;
                r2 += d * d;
            }
            idx[n] = j;
            r2o[n] = r2;
            n++;
        }
    }
    return n;
}

static size_t PHYS_FN(candidates)(const uint32_t *rb, const uint32_t *re, int nr)
{
    size_t c = 0;
    for (int r = 0; r < nr; r++)
        c += re[r] - rb[r];
    return c;
}

static void PHYS_FN(density)(sph_sim *sim)
{
    const cells_grid *g = &sim->grid;
    const double *SPH_RESTRICT x = fields_data(&sim->reg, sim->f_pos);
    const double *SPH_RESTRICT m = fields_data(&sim->reg, sim->f_mass);
    double *SPH_RESTRICT rho = fields_data(&sim->reg, sim->f_rho);
    int64_t *SPH_RESTRICT nbr = sim->f_nbr >= 0 ? fields_data(&sim->reg, sim->f_nbr) : NULL;
    uint64_t *SPH_RESTRICT nmask = fields_data(&sim->reg, sim->f_nmask);
    const kernel_t kd = sim->kd;
    const double s2 = kd.support2;
    int failed = 0;
    /* This rank's cells only: halo particles are neighbours, not outputs. */
    const size_t c_lo = sim->cell_lo, c_hi = sim->cell_hi;
#pragma omp parallel reduction(| : failed) if(sim->reg.n >= SPH_PAR_MIN_PAIRS)
    {
        PHYS_FN(nbuf) b = {0, NULL, NULL, NULL, NULL};
#pragma omp for schedule(dynamic, 32)
        for (size_t c = c_lo; c < c_hi; c++) {
            const uint32_t cb = g->start[c], ce = g->start[c + 1];
            if (cb == ce)
                continue;
            uint32_t rb[CELLS_MAX_RANGES], re[CELLS_MAX_RANGES];
            const int nr = cells_neighbour_ranges(g, c, rb, re);
            if (!PHYS_FN(nbuf_fit)(&b, PHYS_FN(candidates)(rb, re, nr))) {
                failed = 1;
                continue;
            }
            const size_t ncand = PHYS_FN(candidates)(rb, re, nr);
            for (uint32_t i = cb; i < ce; i++) {
                uint64_t *mk = ncand <= PHYS_MASK_BITS ? nmask + (size_t)i * PHYS_MASK_WORDS : NULL;
                const size_t n = PHYS_FN(gather_density)(x, i, rb, re, nr, s2, &b, mk);
                double sum = 0.0;
                if (kd.kind == KERNEL_POLY6) {
                    /* The default density kernel, inlined without the kind dispatch. */
                    for (size_t q = 0; q < n; q++) {
                        double d = kd.h2 - b.r2[q];
                        sum += m[b.idx[q]] * (kd.cw * d * d * d);
                    }
                } else {
                    for (size_t q = 0; q < n; q++)
                        sum += m[b.idx[q]] * kernel_w(&kd, b.r2[q]);
                }
                rho[i] = sum;
                if (nbr)
                    nbr[i] = (int64_t)n;
            }
        }
        free(b.idx);
        free(b.pos);
        free(b.r2);
        free(b.dx);
    }
    sim->pass_failed |= failed;
}

static void PHYS_FN(forces)(sph_sim *sim)
{
    const cells_grid *g = &sim->grid;
    fields_registry *reg = &sim->reg;
    const double *SPH_RESTRICT x = fields_data(reg, sim->f_pos);
    const double *SPH_RESTRICT v = fields_data(reg, sim->f_vel);
    const double *SPH_RESTRICT rho = fields_data(reg, sim->f_rho);
    const double *SPH_RESTRICT p = fields_data(reg, sim->f_p);
    const double *SPH_RESTRICT vol = fields_data(reg, sim->f_vol);
    const double *SPH_RESTRICT pvol = fields_data(reg, sim->f_pvol);
    double *SPH_RESTRICT acc = fields_data(reg, sim->f_acc);
    double *SPH_RESTRICT de = fields_data(reg, sim->f_de);
    double *SPH_RESTRICT xs = fields_data(reg, sim->f_xsph);
    double *SPH_RESTRICT col = fields_data(reg, sim->f_colour);
    double *SPH_RESTRICT nrm = fields_data(reg, sim->f_normal);
    uint8_t *SPH_RESTRICT surf = fields_data(reg, sim->f_surface);
    const kernel_t kp = sim->kp, kv = sim->kv, kd = sim->kd, kc = sim->kc;
    const double s2 = sim->support * sim->support;
    const double mu = sim->sc.viscosity;
    const int use_visc = sim->pass.viscosity && mu > 0.0;
    const int use_xsph = sim->pass.xsph, use_e = sim->pass.internal_energy;
    const int use_surf = sim->pass.surface;
    /* The seed's default pair (spiky pressure, viscosity-kernel laplacian) has a fast path
     * with the kernels written out; other choices go through the kernel dispatch. */
    const int fast = kp.kind == KERNEL_SPIKY && kv.kind == KERNEL_VISCOSITY && !use_e &&
                     !use_surf && kp.h == kv.h;
    const double thr = sim->sc.surface_threshold;
    const uint64_t *SPH_RESTRICT nmask = fields_data(reg, sim->f_nmask);
    /* The masks hold the density kernel's neighbours: usable when its support is the
     * force pass's. */
    const int have_mask = sim->mask_valid && sim->kd.support2 == s2;
    int failed = 0;
    /* This rank's cells only: halo particles are neighbours, not outputs. */
    const size_t c_lo = sim->cell_lo, c_hi = sim->cell_hi;
#pragma omp parallel reduction(| : failed) if(sim->reg.n >= SPH_PAR_MIN_PAIRS)
    {
        PHYS_FN(nbuf) b = {0, NULL, NULL, NULL, NULL};
#pragma omp for schedule(dynamic, 32)
        for (size_t c = c_lo; c < c_hi; c++) {
            const uint32_t cb = g->start[c], ce = g->start[c + 1];
            if (cb == ce)
                continue;
            uint32_t rb[CELLS_MAX_RANGES], re[CELLS_MAX_RANGES];
            const int nr = cells_neighbour_ranges(g, c, rb, re);
            if (!PHYS_FN(nbuf_fit)(&b, PHYS_FN(candidates)(rb, re, nr))) {
                failed = 1;
                continue;
            }
            const int use_mask = have_mask && PHYS_FN(candidates)(rb, re, nr) <= PHYS_MASK_BITS;
            for (uint32_t i = cb; i < ce; i++) {
                const size_t n =
                    use_mask
                        ? PHYS_FN(gather_mask)(x, i, rb, re, nr, nmask + (size_t)i * PHYS_MASK_WORDS, &b)
                        : PHYS_FN(gather)(x, i, rb, re, nr, s2, &b);
                const double *vi = v + (size_t)i * DIM;
                const double pi = p[i], rhoi = rho[i];
                double f[DIM] = {0}, sx[DIM] = {0}, nv[DIM] = {0}, G[9] = {0};
                double dei = 0.0, ci = use_surf ? vol[i] * kernel_w(&kc, 0.0) : 0.0;
                if (fast) {
                    const double h = kp.h, cgp = kp.cg, clv = kv.cl;
                    for (size_t q = 0; q < n; q++) {
                        const uint32_t j = b.idx[q];
                        if (b.r2[q] == 0.0)
                            continue; /* coincident particles: no direction for a gradient */
                        const double rr = sqrt(b.r2[q]), vlj = vol[j];
                        const double *dx = b.dx + q * DIM, *vj = v + (size_t)j * DIM;
                        const double hr = h - rr;
                        /* spiky dW/dr / r and the viscosity laplacian (kernels.h) */
                        const double fp = phys_pressure_factor(pi, vlj, pvol[j], cgp * hr * hr / rr);
                        const double fv = use_visc ? phys_viscosity_factor(mu, vlj, clv * hr) : 0.0;
                        for (int k = 0; k < DIM; k++)
                            f[k] += fp * dx[k] + fv * (vj[k] - vi[k]);
                        if (use_xsph) {
                            const double fx = phys_xsph_factor(vlj, kernel_w(&kd, b.r2[q]));
                            for (int k = 0; k < DIM; k++)
                                sx[k] += fx * (vi[k] - vj[k]);
                        }
                    }
                } else {
                    for (size_t q = 0; q < n; q++) {
                        const uint32_t j = b.idx[q];
                        const double r2 = b.r2[q];
                        if (r2 == 0.0)
                            continue; /* coincident particles: no direction for a gradient */
                        const double rr = sqrt(r2), vlj = vol[j];
                        const double *dx = b.dx + q * DIM, *vj = v + (size_t)j * DIM;
                        const double dwp = kernel_dwdr(&kp, rr) / rr;
                        const double fp = phys_pressure_factor(pi, vlj, pvol[j], dwp);
                        for (int k = 0; k < DIM; k++)
                            f[k] += fp * dx[k];
                        if (use_visc) {
                            const double fv =
                                phys_viscosity_factor(mu, vlj, kernel_lap(&kv, rr));
                            for (int k = 0; k < DIM; k++)
                                f[k] += fv * (vj[k] - vi[k]);
                        }
                        if (use_xsph) {
                            const double fx = phys_xsph_factor(vlj, kernel_w(&kd, r2));
                            for (int k = 0; k < DIM; k++)
                                sx[k] += fx * (vi[k] - vj[k]);
                        }
                        if (use_e) {
                            double vdx = 0.0;
                            for (int k = 0; k < DIM; k++)
                                vdx += (vi[k] - vj[k]) * dx[k];
                            dei += phys_energy_pressure(pi, vlj, pvol[j], rhoi, vdx, dwp);
                            if (use_visc)
                                for (int a = 0; a < DIM; a++)
                                    for (int c2 = 0; c2 < DIM; c2++)
                                        G[a * 3 + c2] += vlj * (vj[c2] - vi[c2]) * dwp * dx[a];
                        }
                        if (use_surf) {
                            ci += vlj * kernel_w(&kc, r2);
                            const double dwc = kernel_dwdr(&kc, rr) / rr;
                            for (int k = 0; k < DIM; k++)
                                nv[k] += vlj * dwc * dx[k];
                        }
                    }
                }
                for (int k = 0; k < DIM; k++)
                    acc[(size_t)i * DIM + k] = f[k] / rhoi;
                if (use_xsph)
                    for (int k = 0; k < DIM; k++)
                        xs[(size_t)i * DIM + k] = sx[k];
                if (use_e)
                    de[i] = dei + (use_visc ? phys_viscous_heating(DIM, G, mu, rhoi) : 0.0);
                if (use_surf) {
                    double nn = 0.0;
                    for (int k = 0; k < DIM; k++) {
                        nrm[(size_t)i * DIM + k] = nv[k];
                        nn += nv[k] * nv[k];
                    }
                    col[i] = ci;
                    surf[i] = sqrt(nn) > thr ? 1 : 0;
                }
            }
        }
        free(b.idx);
        free(b.pos);
        free(b.r2);
        free(b.dx);
    }
    sim->pass_failed |= failed;
}

/* The wcsph force pass: acceleration, d rho/dt (continuity), XSPH, de/dt and the colour
 * field, per particle over its neighbours (fluid and wall particles alike). Wall particles
 * get the acceleration that cancels the body force, so every integrator leaves them at
 * rest without a branch of its own; dynamic walls (Crespo et al. 2007) also get the
 * continuity rate, Adami walls nothing (their density and pressure come from the fluid). */
static void PHYS_FN(forces_wcsph)(sph_sim *sim)
{
    const cells_grid *g = &sim->grid;
    fields_registry *reg = &sim->reg;
    const double *SPH_RESTRICT x = fields_data(reg, sim->f_pos);
    const double *SPH_RESTRICT v = fields_data(reg, sim->f_vel);
    const double *SPH_RESTRICT m = fields_data(reg, sim->f_mass);
    const double *SPH_RESTRICT rho = fields_data(reg, sim->f_rho);
    const double *SPH_RESTRICT vol = fields_data(reg, sim->f_vol);
    const double *SPH_RESTRICT pr = fields_data(reg, sim->f_pvol); /* p / rho^2 */
    const uint8_t *SPH_RESTRICT wall = fields_data(reg, sim->f_wall);
    double *SPH_RESTRICT acc = fields_data(reg, sim->f_acc);
    double *SPH_RESTRICT drho = fields_data(reg, sim->f_drho);
    double *SPH_RESTRICT de = fields_data(reg, sim->f_de);
    double *SPH_RESTRICT xs = fields_data(reg, sim->f_xsph);
    double *SPH_RESTRICT col = fields_data(reg, sim->f_colour);
    double *SPH_RESTRICT nrm = fields_data(reg, sim->f_normal);
    uint8_t *SPH_RESTRICT surf = fields_data(reg, sim->f_surface);
    const kernel_t k = sim->kp, kd = sim->kd, kc = sim->kc;
    const double s2 = sim->support * sim->support;
    const int use_visc = sim->pass.viscosity, use_xsph = sim->pass.xsph;
    const int use_e = sim->pass.internal_energy, use_surf = sim->pass.surface;
    const int cont = sim->pass.continuity && drho;
    const int dyn_walls = cont && !sim->pass.adami;
    const double c0 = sim->sc.sound_speed;
    const double dhc = cont ? sim->sc.delta * k.h * c0 : 0.0;
    const double hyd = sim->sc.rest_density / (c0 * c0); /* d rho / d p at rest */
    double fe[DIM];
    for (int q = 0; q < DIM; q++)
        fe[q] = sim->fext[q];
    const double ach = sim->sc.av_alpha * c0 * k.h, h2 = k.h * k.h;
    const double thr = sim->sc.surface_threshold;
    /* Wendland C2, the default, has dW/dr / r = (cg / h) (1 - q/2)^3: no division per pair. */
    const int wend = k.kind == KERNEL_WENDLAND;
    const double wcg = k.cg / k.h, wih = 0.5 / k.h;
    double fneg[DIM];
    for (int q = 0; q < DIM; q++)
        fneg[q] = -sim->fext[q];
    const uint64_t *SPH_RESTRICT nmask = fields_data(reg, sim->f_nmask);
    const int have_mask = sim->mask_valid && sim->kd.support2 == s2;
    int failed = 0;
    const size_t c_lo = sim->cell_lo, c_hi = sim->cell_hi;
#pragma omp parallel reduction(| : failed) if(sim->reg.n >= SPH_PAR_MIN_PAIRS)
    {
        PHYS_FN(nbuf) b = {0, NULL, NULL, NULL, NULL};
#pragma omp for schedule(dynamic, 32)
        for (size_t c = c_lo; c < c_hi; c++) {
            const uint32_t cb = g->start[c], ce = g->start[c + 1];
            if (cb == ce)
                continue;
            uint32_t rb[CELLS_MAX_RANGES], re[CELLS_MAX_RANGES];
            const int nr = cells_neighbour_ranges(g, c, rb, re);
            if (!PHYS_FN(nbuf_fit)(&b, PHYS_FN(candidates)(rb, re, nr))) {
                failed = 1;
                continue;
            }
            const int use_mask = have_mask && PHYS_FN(candidates)(rb, re, nr) <= PHYS_MASK_BITS;
            for (uint32_t i = cb; i < ce; i++) {
                const int wi = wall ? wall[i] : 0;
                if (wi) {
                    for (int q = 0; q < DIM; q++)
                        acc[(size_t)i * DIM + q] = fneg[q];
                    if (use_xsph)
                        for (int q = 0; q < DIM; q++)
                            xs[(size_t)i * DIM + q] = 0.0;
                    if (use_e)
                        de[i] = 0.0;
                    if (use_surf) {
                        col[i] = 0.0;
                        surf[i] = 0;
                        for (int q = 0; q < DIM; q++)
                            nrm[(size_t)i * DIM + q] = 0.0;
                    }
                    if (cont)
                        drho[i] = 0.0;
                    if (!dyn_walls)
                        continue;
                }
                const size_t n =
                    use_mask
                        ? PHYS_FN(gather_mask)(x, i, rb, re, nr, nmask + (size_t)i * PHYS_MASK_WORDS, &b)
                        : PHYS_FN(gather)(x, i, rb, re, nr, s2, &b);
                const double *vi = v + (size_t)i * DIM;
                const double pri = pr[i], rhoi = rho[i];
                double f[DIM] = {0}, sx[DIM] = {0}, nv[DIM] = {0};
                double dr = 0.0, dei = 0.0, ci = use_surf ? vol[i] * kernel_w(&kc, 0.0) : 0.0;
                for (size_t q = 0; q < n; q++) {
                    const uint32_t j = b.idx[q];
                    const double r2 = b.r2[q];
                    if (r2 == 0.0)
                        continue; /* coincident particles: no direction for a gradient */
                    const double rr = sqrt(r2);
                    const double *dx = b.dx + q * DIM, *vj = v + (size_t)j * DIM;
                    double dwr;
                    if (wend) {
                        const double d = 1.0 - wih * rr;
                        dwr = wcg * d * d * d;
                    } else
                        dwr = kernel_dwdr(&k, rr) / rr;
                    double vdx = 0.0;
                    for (int a = 0; a < DIM; a++)
                        vdx += (vi[a] - vj[a]) * dx[a];
                    if (cont) {
                        dr += phys_continuity(m[j], vdx, dwr);
                        /* diffusion between fluid particles only: a wall's density is not
                         * the fluid's to smooth */
                        if (dhc > 0.0 && !wi && !(wall && wall[j])) {
                            double gdx = 0.0; /* g . (x_j - x_i) */
                            for (int a = 0; a < DIM; a++)
                                gdx -= fe[a] * dx[a];
                            dr += phys_delta_diffusion(dhc, vol[j], rhoi, rho[j], hyd * gdx, dwr);
                        }
                    }
                    if (wi)
                        continue;
                    const double pij = use_visc ? phys_monaghan_pi(ach, h2, vdx, r2, rhoi, rho[j]) : 0.0;
                    const double fa = phys_wc_accel_factor(m[j], pri, pr[j], pij, dwr);
                    for (int a = 0; a < DIM; a++)
                        f[a] += fa * dx[a];
                    if (use_xsph) {
                        const double fx = phys_xsph_factor(vol[j], kernel_w(&kd, r2));
                        for (int a = 0; a < DIM; a++)
                            sx[a] += fx * (vi[a] - vj[a]);
                    }
                    if (use_e)
                        dei += phys_wc_energy(m[j], pri, pr[j], pij, vdx, dwr);
                    if (use_surf) {
                        ci += vol[j] * kernel_w(&kc, r2);
                        const double dwc = kernel_dwdr(&kc, rr) / rr;
                        for (int a = 0; a < DIM; a++)
                            nv[a] += vol[j] * dwc * dx[a];
                    }
                }
                if (cont)
                    drho[i] = dr;
                if (wi)
                    continue;
                for (int a = 0; a < DIM; a++)
                    acc[(size_t)i * DIM + a] = f[a];
                if (use_xsph)
                    for (int a = 0; a < DIM; a++)
                        xs[(size_t)i * DIM + a] = sx[a];
                if (use_e)
                    de[i] = dei;
                if (use_surf) {
                    double nn = 0.0;
                    for (int a = 0; a < DIM; a++) {
                        nrm[(size_t)i * DIM + a] = nv[a];
                        nn += nv[a] * nv[a];
                    }
                    col[i] = ci;
                    surf[i] = sqrt(nn) > thr ? 1 : 0;
                }
            }
        }
        free(b.idx);
        free(b.pos);
        free(b.r2);
        free(b.dx);
    }
    sim->pass_failed |= failed;
}

/* Adami walls: pressure and density of every owned wall particle from its fluid
 * neighbours (physics.h). */
static void PHYS_FN(wall_pressure)(sph_sim *sim)
{
    const cells_grid *g = &sim->grid;
    fields_registry *reg = &sim->reg;
    const double *SPH_RESTRICT x = fields_data(reg, sim->f_pos);
    const uint8_t *SPH_RESTRICT wall = fields_data(reg, sim->f_wall);
    double *SPH_RESTRICT rho = fields_data(reg, sim->f_rho);
    double *SPH_RESTRICT p = fields_data(reg, sim->f_p);
    const kernel_t kd = sim->kd;
    const double s2 = kd.support2;
    const double b0 = sim->tait_b, rho0 = sim->sc.rest_density, gam = sim->sc.eos_gamma;
    double gv[DIM];
    for (int q = 0; q < DIM; q++)
        gv[q] = sim->fext[q];
    int failed = 0;
    const size_t c_lo = sim->cell_lo, c_hi = sim->cell_hi;
#pragma omp parallel reduction(| : failed) if(sim->reg.n >= SPH_PAR_MIN_PAIRS)
    {
        PHYS_FN(nbuf) b = {0, NULL, NULL, NULL, NULL};
#pragma omp for schedule(dynamic, 32)
        for (size_t c = c_lo; c < c_hi; c++) {
            const uint32_t cb = g->start[c], ce = g->start[c + 1];
            uint32_t nw = 0;
            for (uint32_t i = cb; i < ce; i++)
                nw += wall[i];
            if (nw == 0)
                continue;
            uint32_t rb[CELLS_MAX_RANGES], re[CELLS_MAX_RANGES];
            const int nr = cells_neighbour_ranges(g, c, rb, re);
            /* Most walls have no fluid within reach: one scan of the cell's candidates
             * settles them all at p = 0, rho = rho_0 without a neighbour list each. */
            uint32_t nf = 0;
            for (int r = 0; r < nr; r++)
                for (uint32_t j = rb[r]; j < re[r]; j++)
                    nf += 1u - wall[j];
            if (nf == 0) {
                for (uint32_t i = cb; i < ce; i++)
                    if (wall[i]) {
                        p[i] = 0.0;
                        rho[i] = rho0;
                    }
                continue;
            }
            if (!PHYS_FN(nbuf_fit)(&b, PHYS_FN(candidates)(rb, re, nr))) {
                failed = 1;
                continue;
            }
            for (uint32_t i = cb; i < ce; i++) {
                if (!wall[i])
                    continue;
                const size_t n = PHYS_FN(gather)(x, i, rb, re, nr, s2, &b);
                double sw = 0.0, sp = 0.0, sr[DIM] = {0};
                for (size_t q = 0; q < n; q++) {
                    const uint32_t j = b.idx[q];
                    if (wall[j])
                        continue;
                    const double w = kernel_w(&kd, b.r2[q]);
                    const double *dx = b.dx + q * DIM; /* x_w - x_f */
                    sw += w;
                    sp += p[j] * w;
                    for (int a = 0; a < DIM; a++)
                        sr[a] += rho[j] * dx[a] * w;
                }
                double pw = 0.0;
                if (sw > 0.0) {
                    double gs = 0.0;
                    for (int a = 0; a < DIM; a++)
                        gs += gv[a] * sr[a];
                    pw = (sp + gs) / sw;
                }
                if (!(pw > 0.0))
                    pw = 0.0;
                p[i] = pw;
                rho[i] = phys_tait_density(b0, rho0, gam, pw);
            }
        }
        free(b.idx);
        free(b.pos);
        free(b.r2);
        free(b.dx);
    }
    sim->pass_failed |= failed;
}

/* The continuity equation's rate of change along the step's kick: for each owned particle
 * sum_j m_j (A_i - A_j) . grad W_ij with A = a + body force (0 for walls, which stay at rest).
 * The one-stage integrators add dt times this to the rate, which makes the density see the
 * velocity after the kick, as the positions do: with the velocity before it, the density and
 * velocity pair would be a forward-Euler sound wave, which grows at every step. */
static void PHYS_FN(continuity_kick)(sph_sim *sim)
{
    const cells_grid *g = &sim->grid;
    fields_registry *reg = &sim->reg;
    const double *SPH_RESTRICT x = fields_data(reg, sim->f_pos);
    const double *SPH_RESTRICT m = fields_data(reg, sim->f_mass);
    const double *SPH_RESTRICT acc = fields_data(reg, sim->f_acc);
    const uint8_t *SPH_RESTRICT wall = fields_data(reg, sim->f_wall);
    double *SPH_RESTRICT out = fields_data(reg, sim->f_drho_kick);
    const kernel_t k = sim->kp;
    const double s2 = sim->support * sim->support;
    const int adami = sim->pass.adami;
    const int wend = k.kind == KERNEL_WENDLAND;
    const double wcg = k.cg / k.h, wih = 0.5 / k.h;
    double fe[DIM];
    for (int q = 0; q < DIM; q++)
        fe[q] = sim->fext[q];
    int failed = 0;
    const size_t c_lo = sim->cell_lo, c_hi = sim->cell_hi;
#pragma omp parallel reduction(| : failed) if(sim->reg.n >= SPH_PAR_MIN_PAIRS)
    {
        PHYS_FN(nbuf) b = {0, NULL, NULL, NULL, NULL};
#pragma omp for schedule(dynamic, 32)
        for (size_t c = c_lo; c < c_hi; c++) {
            const uint32_t cb = g->start[c], ce = g->start[c + 1];
            if (cb == ce)
                continue;
            uint32_t rb[CELLS_MAX_RANGES], re[CELLS_MAX_RANGES];
            const int nr = cells_neighbour_ranges(g, c, rb, re);
            if (!PHYS_FN(nbuf_fit)(&b, PHYS_FN(candidates)(rb, re, nr))) {
                failed = 1;
                continue;
            }
            for (uint32_t i = cb; i < ce; i++) {
                out[i] = 0.0;
                if (adami && wall && wall[i])
                    continue; /* its density comes from the fluid */
                const size_t n = PHYS_FN(gather)(x, i, rb, re, nr, s2, &b);
                double ai[DIM], sum = 0.0;
                for (int a = 0; a < DIM; a++)
                    ai[a] = acc[(size_t)i * DIM + a] + fe[a];
                for (size_t q = 0; q < n; q++) {
                    const uint32_t j = b.idx[q];
                    const double rr = sqrt(b.r2[q]);
                    const double *dx = b.dx + q * DIM;
                    double adx = 0.0;
                    for (int a = 0; a < DIM; a++)
                        adx += (ai[a] - (acc[(size_t)j * DIM + a] + fe[a])) * dx[a];
                    double dwr;
                    if (wend) {
                        const double d = 1.0 - wih * rr;
                        dwr = wcg * d * d * d;
                    } else
                        dwr = kernel_dwdr(&k, rr) / rr;
                    sum += phys_continuity(m[j], adx, dwr);
                }
                out[i] = sum;
            }
        }
        free(b.idx);
        free(b.pos);
        free(b.r2);
        free(b.dx);
    }
    sim->pass_failed |= failed;
}
