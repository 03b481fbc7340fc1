/* scene/check: scene_finalize, the checks across keys that no single key's reader can make
 * (boxes inside the domain and on the fluid side of every wall plane, stop after start, the
 * scheme's keys against each other, the limits on what drives a run's cost) and the derived
 * values (h, h_factor, floor point, sound speed, the expected top speed, the default density
 * band).
 *
 * Invariants:
 * - scene_finalize is idempotent and follows later overrides: derived values are recomputed
 *   from what was given (kept in scene_priv), never from an earlier derived value.
 * - Checks run in a fixed order and the first failure is reported, naming the key where it
 *   was set: "FILE:LINE: key 'a.b': ..." or "--set a.b: ...".
 * - Nothing here belongs to one scheme: a scheme's own cross-key checks are its
 *   check_scene hook (schemes/), run after these through scene_fail_key; a default that
 *   depends on the scheme lives beside its key in the key table (scene/keys.c). */
#include "scene/scene.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "scene/keys.h"
#include "scene/files.h"
#include "scene/motion.h"
#include "scene/shapes.h"

/* A failure of a check across keys, named where key `path` was set (pp), or at line 1 of
 * the file when it came from a default. */
#ifdef __GNUC__
__attribute__((format(printf, 5, 6)))
#endif
static sph_status fail_at(const scene *s, const prov *pp, const char *path, sph_error *err,
                          const char *fmt, ...)
{
    char what[SPH_ERRMSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (pp && pp->src == SRC_SET)
        return err_set(err, SPH_ERR_INPUT, "--set %s: %s", path, what);
    if (pp && pp->src == SRC_FILE)
        return err_set(err, SPH_ERR_INPUT, "%s:%d: key '%s': %s", s->file, pp->line, path, what);
    return err_set(err, SPH_ERR_INPUT, "%s:1: key '%s': %s", s->file, path, what);
}

sph_status scene_fail_key(const scene *s, const char *path, sph_error *err, const char *fmt, ...)
{
    char what[SPH_ERRMSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    const scene_priv *pv = s->priv;
    const int k = find_top(path);
    return fail_at(s, pv && k >= 0 ? &pv->top[k] : NULL, path, err, "%s", what);
}

sph_status scene_fail_item(const scene *s, const list_def *L, const char *lpath, int k,
                           const char *key, sph_error *err, const char *fmt, ...)
{
    char what[SPH_ERRMSG_LEN], path[160];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (key)
        snprintf(path, sizeof path, "%s.%d.%s", lpath, k, key);
    else
        snprintf(path, sizeof path, "%s.%d", lpath, k);
    const scene_priv *pv = s->priv;
    const int j = key ? find_item_key(L, key) : -1;
    prov pp = {SRC_FILE, 1}; /* no provenance (a scene made in code): the file's first line */
    if (pv && j >= 0 && pv->item[L->id][k][j].src != SRC_DEFAULT)
        pp = pv->item[L->id][k][j]; /* where the key was set */
    else if (pv && pv->item_line[L->id][k] > 0)
        pp = (prov){SRC_FILE, pv->item_line[L->id][k]}; /* a default: the item's line */
    else if (pv)
        pp.src = SRC_SET; /* an item made by --set */
    return fail_at(s, &pp, path, err, "%s", what);
}

const char *scene_h_key(const scene *s)
{
    const scene_priv *pv = s->priv;
    return pv && pv->h_given > 0.0 ? "kernel.h" : "fluid.spacing";
}

static const char axis_name[3] = {'x', 'y', 'z'};

/* A block or emitter box: lo < hi, inside the domain, on the fluid side of every plane. */
static sph_status check_box(const scene *s, const scene_priv *pv, const list_def *L,
                            const char *lpath, int k, const scene_box *b, sph_error *err)
{
    const prov *plo = &pv->item[L->id][k][find_item_key(L, "lo")];
    const prov *phi = &pv->item[L->id][k][find_item_key(L, "hi")];
    char path[128], x[40], y[40];
    for (int a = 0; a < s->dim; a++) {
        double ext = s->domain.hi[a] - s->domain.lo[a];
        double tol = 1e-9 * ext; /* a box given as the domain edge must not fail by rounding */
        fmt_num(x, sizeof x, b->hi[a]);
        fmt_num(y, sizeof y, b->lo[a]);
        if (!(b->lo[a] < b->hi[a])) {
            snprintf(path, sizeof path, "%s.%d.hi", lpath, k);
            return fail_at(s, phi, path, err, "component %c: hi %s is not above lo %s",
                           axis_name[a], x, y);
        }
        if (b->lo[a] < s->domain.lo[a] - tol) {
            snprintf(path, sizeof path, "%s.%d.lo", lpath, k);
            fmt_num(x, sizeof x, s->domain.lo[a]);
            return fail_at(s, plo, path, err,
                           "component %c: lo %s lies outside the domain (domain.lo %c = %s)",
                           axis_name[a], y, axis_name[a], x);
        }
        if (b->hi[a] > s->domain.hi[a] + tol) {
            snprintf(path, sizeof path, "%s.%d.hi", lpath, k);
            fmt_num(y, sizeof y, s->domain.hi[a]);
            return fail_at(s, phi, path, err,
                           "component %c: hi %s lies outside the domain (domain.hi %c = %s)",
                           axis_name[a], x, axis_name[a], y);
        }
    }
    double diag = 0.0;
    for (int a = 0; a < s->dim; a++)
        diag += (s->domain.hi[a] - s->domain.lo[a]) * (s->domain.hi[a] - s->domain.lo[a]);
    double tol = 1e-9 * sqrt(diag);
    for (int p = 0; p < s->nplanes; p++) {
        const scene_plane *pl = &s->planes[p];
        for (int corner = 0; corner < (1 << s->dim); corner++) {
            double cpos[3] = {0.0, 0.0, 0.0}, dist = 0.0;
            for (int a = 0; a < s->dim; a++) {
                cpos[a] = (corner >> a & 1) ? b->hi[a] : b->lo[a];
                dist += (cpos[a] - pl->point[a]) * pl->normal[a];
            }
            if (dist < -tol) {
                char cs[128];
                fmt_vec(cs, sizeof cs, cpos, s->dim);
                snprintf(path, sizeof path, "%s.%d", lpath, k);
                return fail_at(s, plo, path, err,
                               "the %s's corner %s lies behind wall plane walls.planes.%d "
                               "(outside its fluid side)",
                               L->item_what, cs, p);
            }
        }
    }
    return SPH_OK;
}

/* ------------------------------------------------------------------------------------ */
/* Checks and derived values of every scheme                                              */

/* The scene's expected top speed (the speed check's reference) and, when not given,
 * scheme.sound_speed: 10 x the free-fall speed from the highest fluid or the fastest initial
 * velocity. Derived for every scheme (the dump shows it), used by the schemes that have a
 * sound speed. */
static void derive_speeds(scene *s, const scene_priv *pv)
{
    double g2 = 0.0, vmax = 0.0, hmax = 0.0;
    for (int a = 0; a < s->dim; a++)
        g2 += s->gravity[a] * s->gravity[a];
    const double g = sqrt(g2);
    for (int k = 0; k < s->nblocks + s->nemitters; k++) {
        const scene_box *b = k < s->nblocks ? &s->blocks[k].box : &s->emitters[k - s->nblocks].box;
        const double *v = k < s->nblocks ? s->blocks[k].velocity
                                         : s->emitters[k - s->nblocks].velocity;
        double vv = 0.0, top = 0.0;
        for (int a = 0; a < s->dim; a++) {
            vv += v[a] * v[a];
            /* the box corner highest against gravity */
            double up = g > 0.0 ? -s->gravity[a] / g : 0.0;
            top += ((up > 0.0 ? b->hi[a] : b->lo[a]) - s->floor_point[a]) * up;
        }
        if (k < s->nblocks) { /* shapes: a rotating or sheared block's fastest corner */
            const double vb = scene_block_speed_bound(s, &s->blocks[k]);
            if (vb > sqrt(vv))
                vv = vb * vb;
        }
        vmax = sqrt(vv) > vmax ? sqrt(vv) : vmax;
        hmax = top > hmax ? top : hmax;
    }
    for (int k = 0; k < s->ninlets; k++) { /* an inlet's fluid enters at its speed */
        double vv = 0.0;
        for (int a = 0; a < s->dim; a++)
            vv += s->inlets[k].velocity[a] * s->inlets[k].velocity[a];
        vmax = sqrt(vv) > vmax ? sqrt(vv) : vmax;
    }
    double ftop, fv; /* fluid.files: the highest and the fastest file particle */
    scene_files_extent(s, &ftop, &fv);
    hmax = ftop > hmax ? ftop : hmax;
    vmax = fv > vmax ? fv : vmax;
    double vff = sqrt(2.0 * g * hmax);
    /* The speed check's reference adds what the scheduled forces can give over the run
     * (|a| times the part of their window before run.end_time): a pushed block is fast on
     * purpose. The sound speed keeps its own rule. */
    double forced = 0.0;
    for (int f = 0; f < s->nforces; f++) {
        double a2 = 0.0, t1 = s->forces[f].stop < s->t_end ? s->forces[f].stop : s->t_end;
        for (int a = 0; a < s->dim; a++)
            a2 += s->forces[f].accel[a] * s->forces[f].accel[a];
        if (t1 > s->forces[f].start)
            forced += sqrt(a2) * (t1 - s->forces[f].start);
    }
    s->expected_speed = vff + vmax + forced;
    if (pv->c0_given > 0.0)
        return;
    s->sound_speed = 10.0 * (vff > vmax ? vff : vmax);
}

/* checks.density_min/max when not given: the scheme's band, beside the keys (keys.c). */
static void derive_checks(scene *s, const scene_priv *pv)
{
    double lo, hi;
    keys_default_density_band(s, &lo, &hi);
    if (pv->top[find_top("checks.density_min")].src == SRC_DEFAULT)
        s->check_density_min = lo;
    if (pv->top[find_top("checks.density_max")].src == SRC_DEFAULT)
        s->check_density_max = hi;
}

/* The limits on what drives the cost of a run and that one scene alone can check: h against
 * the spacing (the neighbours per particle and the lattice-mass sum grow as (h/s)^dim), the
 * step against the run, the output interval against the step. The grid and the particle
 * count need the kernels' support: model_finalize_scene checks them. */
static sph_status check_limits(const scene *s, const scene_priv *pv, sph_error *err)
{
    char x[40], y[40];
    const double ratio = s->h / s->spacing;
    if (!(ratio <= SCENE_MAX_H_RATIO)) {
        const char *key = pv->h_given > 0.0 ? "kernel.h" : "kernel.h_factor";
        fmt_num(x, sizeof x, s->h);
        fmt_num(y, sizeof y, s->spacing);
        return scene_fail_key(s, key, err,
                              "h = %s m is %.3g times fluid.spacing %s m; the limit is %g "
                              "(neighbours per particle grow as (h/spacing)^dim)",
                              x, ratio, y, (double)SCENE_MAX_H_RATIO);
    }
    if (s->dt > s->t_end) {
        fmt_num(x, sizeof x, s->dt);
        fmt_num(y, sizeof y, s->t_end);
        return scene_fail_key(s, "integrator.dt", err,
                              "the step %s s is longer than the run (run.end_time %s s)", x, y);
    }
    if (s->output_interval > 0.0 && !s->adaptive && s->output_interval < s->dt) {
        fmt_num(x, sizeof x, s->output_interval);
        fmt_num(y, sizeof y, s->dt);
        return scene_fail_key(s, "output.interval", err,
                              "%s s is shorter than the step integrator.dt %s s (a snapshot "
                              "every step at most: give at least the step, or use "
                              "--snapshot-every)",
                              x, y);
    }
    return SPH_OK;
}

static sph_status check_obstacles_have_particles(const scene *s, const scene_priv *pv,
                                                 sph_error *err)
{
    if (s->nobstacles > 0 && s->wall_particles == WALLP_NONE)
        return fail_at(s, &pv->item[LIST_OBSTACLES][0][0], "boundary.obstacles", err,
                       "obstacles are made of wall particles: set boundary.particles to "
                       "dynamic or adami");
    return SPH_OK;
}


static sph_status check_domain(const scene *s, const scene_priv *pv, sph_error *err)
{
    char x[40], y[40];
    for (int a = 0; a < s->dim; a++)
        if (!(s->domain.lo[a] < s->domain.hi[a])) {
            fmt_num(x, sizeof x, s->domain.hi[a]);
            fmt_num(y, sizeof y, s->domain.lo[a]);
            return fail_at(s, &pv->top[find_top("domain.hi")], "domain.hi", err,
                           "component %c: hi %s is not above domain.lo %s", axis_name[a], x, y);
        }
    return SPH_OK;
}

/* Normalise plane normals. A normal already of unit length is left alone so that
 * finalizing twice, or finalizing a re-read dump, gives the same bits. */
static sph_status normalise_planes(scene *s, const scene_priv *pv, sph_error *err)
{
    char path[128];
    for (int p = 0; p < s->nplanes; p++) {
        double *nv = s->planes[p].normal, len2 = 0.0;
        for (int a = 0; a < s->dim; a++)
            len2 += nv[a] * nv[a];
        double len = sqrt(len2);
        if (!(len > 0.0)) {
            snprintf(path, sizeof path, "walls.planes.%d.normal", p);
            return fail_at(s, &pv->item[LIST_PLANES][p][find_item_key(&plane_list, "normal")],
                           path, err, "the normal has zero length");
        }
        if (fabs(len - 1.0) > 4e-16)
            for (int a = 0; a < s->dim; a++)
                nv[a] /= len;
    }
    return SPH_OK;
}

/* A scheduled item's stop time above its start ("value X is not above start Y" + tail). */
static sph_status check_stop(const scene *s, const scene_priv *pv, const list_def *L,
                             const char *lpath, int k, double start, double stop,
                             const char *tail, sph_error *err)
{
    char x[40], y[40], path[128];
    if (stop > start)
        return SPH_OK;
    snprintf(path, sizeof path, "%s.%d.stop", lpath, k);
    fmt_num(x, sizeof x, stop);
    fmt_num(y, sizeof y, start);
    return fail_at(s, &pv->item[L->id][k][find_item_key(L, "stop")], path, err,
                   "value %s is not above start %s%s", x, y, tail);
}

/* Blocks and emitters in the domain, emitters that stop after they start, some fluid. */
static sph_status check_fluid(const scene *s, const scene_priv *pv, sph_error *err)
{
    sph_status st;
    for (int k = 0; k < s->nblocks; k++)
        if ((st = check_box(s, pv, &block_list, "fluid.blocks", k, &s->blocks[k].box, err)))
            return st;
    for (int k = 0; k < s->nemitters; k++) {
        const scene_emitter *e = &s->emitters[k];
        if ((st = check_box(s, pv, &emitter_list, "fluid.emitters", k, &e->box, err)))
            return st;
        if (e->stop >= 0.0 &&
            (st = check_stop(s, pv, &emitter_list, "fluid.emitters", k, e->start, e->stop,
                             " (use a negative stop for never)", err)))
            return st;
    }
    if (s->nblocks + s->nemitters + s->ninlets + s->nfiles == 0) {
        int sec = find_section("fluid");
        prov pp = {SRC_FILE, pv->section_line[sec] ? pv->section_line[sec] : 1};
        return fail_at(s, &pp, "fluid.blocks", err,
                       "the scene has no fluid: give at least one block (fluid.blocks), "
                       "emitter (fluid.emitters) or inlet (boundary.inlets), or a particle "
                       "file (fluid.files)");
    }
    return SPH_OK;
}

/* Inlets: a face flat along one axis, inside the domain, holding lattice points, with the
 * velocity along that axis; the first layer inside the domain. Outlets: a face of the
 * scene's dimension, each once. */
static sph_status check_open(const scene *s, const scene_priv *pv, sph_error *err)
{
    char path[128], x[40];
    for (int k = 0; k < s->ninlets; k++) {
        const scene_inlet *in = &s->inlets[k];
        const prov *plo = &pv->item[LIST_INLETS][k][find_item_key(&inlet_list, "lo")];
        const prov *pvel = &pv->item[LIST_INLETS][k][find_item_key(&inlet_list, "velocity")];
        const double sp = in->spacing > 0.0 ? in->spacing : s->spacing;
        int axis = -1, flat = 0;
        for (int a = 0; a < s->dim; a++)
            if (in->box.lo[a] == in->box.hi[a]) {
                axis = a;
                flat++;
            }
        snprintf(path, sizeof path, "boundary.inlets.%d.lo", k);
        if (flat != 1)
            return fail_at(s, plo, path, err,
                           "the inlet's face must be flat along exactly one axis (lo and hi "
                           "equal there, the flow axis); here %d axes are",
                           flat);
        for (int a = 0; a < s->dim; a++) {
            if (in->box.lo[a] < s->domain.lo[a] || in->box.hi[a] > s->domain.hi[a] ||
                in->box.lo[a] > in->box.hi[a])
                return fail_at(s, plo, path, err,
                               "component %c: the inlet's face [lo, hi] must lie inside the "
                               "domain with lo <= hi",
                               axis_name[a]);
            if (a != axis && floor((in->box.hi[a] - in->box.lo[a]) / sp + 1e-9) < 1.0) {
                fmt_num(x, sizeof x, sp);
                return fail_at(s, plo, path, err,
                               "component %c: the inlet's face is narrower than its spacing "
                               "%s m: it holds no lattice point",
                               axis_name[a], x);
            }
        }
        if (s->periodic[axis])
            return fail_at(s, plo, path, err, "the flow axis %c is periodic (domain.periodic): "
                           "an inlet needs a wall or an outlet downstream, not a wrap",
                           axis_name[axis]);
        snprintf(path, sizeof path, "boundary.inlets.%d.velocity", k);
        for (int a = 0; a < s->dim; a++)
            if ((a == axis) != (in->velocity[a] != 0.0))
                return fail_at(s, pvel, path, err,
                               "the velocity must be along the flow axis %c (the face's "
                               "normal), non-zero there and zero across it",
                               axis_name[axis]);
        const double first = in->box.lo[axis] + (in->velocity[axis] > 0 ? 0.5 : -0.5) * sp;
        if (first <= s->domain.lo[axis] || first >= s->domain.hi[axis])
            return fail_at(s, pvel, path, err,
                           "the first layer (half a spacing from the face, downstream) lies "
                           "outside the domain: the velocity points out of it");
        if (in->stop >= 0.0) {
            sph_status st = check_stop(s, pv, &inlet_list, "boundary.inlets", k, in->start,
                                       in->stop, " (use a negative stop for never)", err);
            if (st)
                return st;
        }
    }
    for (int k = 0; k < s->noutlets; k++) {
        const prov *pf = &pv->item[LIST_OUTLETS][k][find_item_key(&outlet_list, "face")];
        snprintf(path, sizeof path, "boundary.outlets.%d.face", k);
        if (s->outlets[k].face / 2 >= s->dim)
            return fail_at(s, pf, path, err, "a %dD scene has no %c face", s->dim,
                           axis_name[s->outlets[k].face / 2]);
        for (int j = 0; j < k; j++)
            if (s->outlets[j].face == s->outlets[k].face)
                return fail_at(s, pf, path, err, "the face is already boundary.outlets.%d", j);
        if (s->periodic[s->outlets[k].face / 2])
            return fail_at(s, pf, path, err, "axis %c is periodic (domain.periodic): its faces "
                           "wrap, they cannot be an outlet", axis_name[s->outlets[k].face / 2]);
    }
    return SPH_OK;
}

/* probes.list: unique names, points inside the domain, a gauge of some length, a flow
 * plane's normal (normalised here, idempotently), a force on an obstacle that exists and is
 * made of wall particles. */
static sph_status probe_inside(const scene *s, const scene_priv *pv, int k, const char *key,
                               const double *x, sph_error *err)
{
    char path[128], v[128];
    const prov *pp = &pv->item[LIST_PROBES][k][find_item_key(&probe_list, key)];
    for (int a = 0; a < s->dim; a++) {
        const double tol = 1e-9 * (s->domain.hi[a] - s->domain.lo[a]);
        if (!(x[a] >= s->domain.lo[a] - tol && x[a] <= s->domain.hi[a] + tol)) {
            snprintf(path, sizeof path, "probes.list.%d.%s", k, key);
            fmt_vec(v, sizeof v, x, s->dim);
            return fail_at(s, pp, path, err, "%s lies outside the domain (component %c)", v,
                           axis_name[a]);
        }
    }
    return SPH_OK;
}

/* Point probes' interpolation, wall face, sensor face and sampling window: point probes
 * only; a wall face needs wall particles; a sensor face needs a normal and at most
 * PROBE_MAX_SENSOR_POINTS quadrature points; a window no longer than the row interval. */
static const prov *probe_key_prov(const scene_priv *pv, int k, const char *key,
                                  const prov *at_item)
{
    const prov *pp = &pv->item[LIST_PROBES][k][find_item_key(&probe_list, key)];
    return pp->src == SRC_DEFAULT && at_item->line > 0 ? at_item : pp;
}

static sph_status check_probe_sensor(scene *s, const scene_priv *pv, int k, sph_error *err)
{
    scene_probe *q = &s->probes[k];
    char path[128];
    /* a key left at its default is named at the probe's line */
    const prov at_item = {SRC_FILE, pv->item_line[LIST_PROBES][k]};
#define PROBE_KEY_AT(key) (snprintf(path, sizeof path, "probes.list.%d.%s", k, key), \
                           probe_key_prov(pv, k, key, &at_item))
    if (q->kind != PROBE_POINT) {
        /* by value: a resolved scene (a snapshot's) lists every key at its default */
        const double *nv = q->sensor_normal;
        const char *set = q->interpolation != PROBE_INTERP_KERNEL ? "interpolation"
                          : q->on_wall                             ? "on_wall"
                          : q->sensor_shape != PROBE_SENSOR_DISC   ? "sensor_shape"
                          : q->sensor_radius != 0.0                ? "sensor_radius"
                          : (nv[0] != 0.0 || nv[1] != 0.0 || nv[2] != 0.0) ? "sensor_normal"
                          : q->sample_period != 0.0                ? "sample_period"
                                                                   : NULL;
        if (set) {
            const prov *pp = PROBE_KEY_AT(set);
            return fail_at(s, pp, path, err, "%s applies to point probes only", set);
        }
        return SPH_OK;
    }
    if (q->on_wall && s->wall_particles == WALLP_NONE) {
        const prov *pp = PROBE_KEY_AT("on_wall");
        return fail_at(s, pp, path, err,
                       "a probe on a wall face reads the wall particles: set "
                       "boundary.particles to dynamic or adami");
    }
    if (q->sensor_radius > 0.0) {
        double len2 = 0.0;
        for (int a = 0; a < s->dim; a++)
            len2 += q->sensor_normal[a] * q->sensor_normal[a];
        if (!(len2 > 0.0)) {
            const prov *pp = PROBE_KEY_AT("sensor_normal");
            return fail_at(s, pp, path, err,
                           "a sensor face (sensor_radius > 0) needs a normal of non-zero length");
        }
        if (fabs(sqrt(len2) - 1.0) > 4e-16)
            for (int a = 0; a < s->dim; a++)
                q->sensor_normal[a] /= sqrt(len2);
        /* quadrature cells of at most a quarter spacing, at least 4 across the face */
        const double n = ceil(2.0 * q->sensor_radius / (0.25 * s->spacing));
        const double cells = s->dim == 3 ? n * n : n;
        if (!(cells <= PROBE_MAX_SENSOR_POINTS)) {
            const prov *pp = PROBE_KEY_AT("sensor_radius");
            return fail_at(s, pp, path, err,
                           "the sensor face %g m needs %.0f quadrature points, more than %d "
                           "(cells of a quarter fluid.spacing)",
                           q->sensor_radius, cells, PROBE_MAX_SENSOR_POINTS);
        }
    }
    if (q->sample_period > s->probes_interval) {
        const prov *pp = PROBE_KEY_AT("sample_period");
        return fail_at(s, pp, path, err,
                       "the sampling window %g s is longer than probes.interval %g s",
                       q->sample_period, s->probes_interval);
    }
    int windowed = 0;
    for (int j = 0; j <= k; j++)
        windowed += s->probes[j].kind == PROBE_POINT && s->probes[j].sample_period > 0.0;
    if (q->sample_period > 0.0 && windowed > PROBE_MAX_WINDOWED) {
        const prov *pp = PROBE_KEY_AT("sample_period");
        return fail_at(s, pp, path, err, "more than %d probes with a sampling window",
                       PROBE_MAX_WINDOWED);
    }
#undef PROBE_KEY_AT
    return SPH_OK;
}

static sph_status check_probes(scene *s, const scene_priv *pv, sph_error *err)
{
    char path[128];
    sph_status st;
    for (int k = 0; k < s->nprobes; k++) {
        scene_probe *q = &s->probes[k];
        const prov *item = &pv->item[LIST_PROBES][k][find_item_key(&probe_list, "name")];
        for (int j = 0; j < k; j++)
            if (strcmp(s->probes[j].name, q->name) == 0) {
                snprintf(path, sizeof path, "probes.list.%d.name", k);
                return fail_at(s, item, path, err, "the name '%s' is taken by probes.list.%d",
                               q->name, j);
            }
        if (q->kind != PROBE_FORCE && (st = probe_inside(s, pv, k, "point", q->point, err)))
            return st;
        if (q->kind == PROBE_GAUGE) {
            if ((st = probe_inside(s, pv, k, "end", q->end, err)))
                return st;
            double len2 = 0.0;
            for (int a = 0; a < s->dim; a++)
                len2 += (q->end[a] - q->point[a]) * (q->end[a] - q->point[a]);
            snprintf(path, sizeof path, "probes.list.%d.end", k);
            const prov *pe = &pv->item[LIST_PROBES][k][find_item_key(&probe_list, "end")];
            if (!(len2 > 0.0))
                return fail_at(s, pe, path, err, "the gauge has zero length (end = point)");
            if (sqrt(len2) / (0.25 * s->spacing) > PROBE_MAX_GAUGE_POINTS)
                return fail_at(s, pe, path, err,
                               "the gauge is longer than %d quarter spacings (fluid.spacing)",
                               PROBE_MAX_GAUGE_POINTS);
        }
        if (q->kind == PROBE_FLOW) {
            double len2 = 0.0;
            for (int a = 0; a < s->dim; a++)
                len2 += q->normal[a] * q->normal[a];
            if (!(len2 > 0.0)) {
                snprintf(path, sizeof path, "probes.list.%d.normal", k);
                return fail_at(s, &pv->item[LIST_PROBES][k][find_item_key(&probe_list, "normal")],
                               path, err, "a flow probe needs a normal of non-zero length");
            }
            if (fabs(sqrt(len2) - 1.0) > 4e-16)
                for (int a = 0; a < s->dim; a++)
                    q->normal[a] /= sqrt(len2);
        }
        if (q->kind == PROBE_FORCE) {
            snprintf(path, sizeof path, "probes.list.%d.obstacle", k);
            const prov *po = &pv->item[LIST_PROBES][k][find_item_key(&probe_list, "obstacle")];
            const prov at_item = {SRC_FILE, pv->item_line[LIST_PROBES][k]};
            if (po->src == SRC_DEFAULT && at_item.line > 0)
                po = &at_item; /* the default obstacle 0: name the probe's line */
            if (s->wall_particles == WALLP_NONE)
                return fail_at(s, po, path, err,
                               "a force probe sums over the obstacle's wall particles: set "
                               "boundary.particles to dynamic or adami");
            if (q->solid >= 0) {
                snprintf(path, sizeof path, "probes.list.%d.solid", k);
                if (q->solid >= s->nsolids)
                    return fail_at(s, &pv->item[LIST_PROBES][k][find_item_key(&probe_list, "solid")],
                                   path, err, "solid %d does not exist (boundary.solids has %d)",
                                   q->solid, s->nsolids);
            } else if (q->obstacle >= s->nobstacles)
                return fail_at(s, po, path, err,
                               "obstacle %d does not exist (boundary.obstacles has %d)",
                               q->obstacle, s->nobstacles);
        }
        if ((st = check_probe_sensor(s, pv, k, err)))
            return st;
    }
    return SPH_OK;
}

/* Derived values, recomputed from what was given so that finalize stays idempotent and
 * follows later overrides. */
static void derive_lengths(scene *s, const scene_priv *pv)
{
    if (pv->top[find_top("kernel.h_factor")].src == SRC_DEFAULT)
        s->h_factor = keys_default_h_factor(s->scheme);
    s->h = pv->h_given > 0.0 ? pv->h_given : s->h_factor * s->spacing;
    if (pv->top[find_top("energy.floor_point")].src == SRC_DEFAULT)
        for (int a = 0; a < 3; a++)
            s->floor_point[a] = a < s->dim ? s->domain.lo[a] : 0.0;
}

/* ------------------------------------------------------------------------------------ */
/* Periodic boundaries (domain.periodic) and the analytic initial velocity                 */

/* A periodic axis has no wall on its faces: no wall plane facing along it, no open top on
 * it; a block spanning its whole period continues its lattice across the wrap. The
 * initial velocity field's own needs. Sets s->periodic. */
static sph_status check_periodic(scene *s, const scene_priv *pv, sph_error *err)
{
    char path[128], x[40], y[40];
    for (int a = 0; a < 3; a++)
        s->periodic[a] = 0;
    for (int q = 0; q < s->nperiodic; q++) {
        const int a = s->periodic_axes[q][0] - 'x';
        if (a >= s->dim)
            return scene_fail_key(s, "domain.periodic", err, "axis %c does not exist in %dD",
                                  axis_name[a], s->dim);
        s->periodic[a] = 1;
    }
    for (int a = 0; a < s->dim; a++) {
        if (!s->periodic[a])
            continue;
        double g2 = 0.0;
        for (int b = 0; b < s->dim; b++)
            g2 += s->gravity[b] * s->gravity[b];
        if (s->box_walls && s->box_open_top && fabs(s->gravity[a]) > 1e-12 * sqrt(g2))
            return scene_fail_key(s, "walls.open_top", err,
                                  "the open top lies on periodic axis %c (domain.periodic), "
                                  "which has no faces to leave open",
                                  axis_name[a]);
        /* heights along a periodic axis jump by the period at the wrap */
        if (s->gravity[a] != 0.0)
            return scene_fail_key(s, "physics.gravity", err,
                                  "has a component along periodic axis %c (domain.periodic), "
                                  "where the potential energy has no height to refer to: "
                                  "drive a periodic flow with physics.forces",
                                  axis_name[a]);
        for (int p = 0; p < s->nplanes; p++)
            if (fabs(s->planes[p].normal[a]) > 1e-12) {
                snprintf(path, sizeof path, "walls.planes.%d.normal", p);
                return fail_at(s, &pv->item[LIST_PLANES][p][find_item_key(&plane_list, "normal")],
                               path, err,
                               "the wall plane faces along periodic axis %c (domain.periodic): "
                               "a periodic axis has no walls",
                               axis_name[a]);
            }
        const double L = s->domain.hi[a] - s->domain.lo[a];
        for (int k = 0; k < s->nblocks; k++) {
            const scene_block *b = &s->blocks[k];
            const double sp = b->spacing > 0 ? b->spacing : s->spacing, c = L / sp;
            const int spans = b->box.hi[a] - b->box.lo[a] > L - 1e-9 * L;
            if (spans && fabs(c - floor(c + 0.5)) > 1e-6) {
                snprintf(path, sizeof path, "fluid.blocks.%d.hi", k);
                fmt_num(x, sizeof x, L);
                fmt_num(y, sizeof y, sp);
                return fail_at(s, &pv->item[LIST_BLOCKS][k][find_item_key(&block_list, "hi")],
                               path, err,
                               "the block spans periodic axis %c, whose period %s m is not a "
                               "whole number of spacings %s m: its lattice would not continue "
                               "across the wrap",
                               axis_name[a], x, y);
            }
        }
    }
    if (s->initial_velocity == SCENE_INITIAL_TAYLOR_GREEN) {
        if (!s->periodic[0] || !s->periodic[1])
            return scene_fail_key(s, "fluid.initial_velocity", err,
                                  "taylor_green needs a domain periodic in x and y "
                                  "(domain.periodic: [x, y])");
        const double lx = s->domain.hi[0] - s->domain.lo[0], ly = s->domain.hi[1] - s->domain.lo[1];
        if (fabs(lx - ly) > 1e-9 * lx) {
            fmt_num(x, sizeof x, lx);
            fmt_num(y, sizeof y, ly);
            return scene_fail_key(s, "fluid.initial_velocity", err,
                                  "taylor_green needs equal x and y periods, the domain's are "
                                  "%s m and %s m",
                                  x, y);
        }
        if (!(s->initial_amplitude > 0.0))
            return scene_fail_key(s, "fluid.initial_amplitude", err,
                                  "fluid.initial_velocity taylor_green needs an amplitude "
                                  "above 0");
        /* the speed check's reference and the derived sound speed see the field */
        s->expected_speed += s->initial_amplitude;
        if (pv->c0_given <= 0.0 && s->sound_speed < 10.0 * s->initial_amplitude)
            s->sound_speed = 10.0 * s->initial_amplitude;
    }
    return SPH_OK;
}

/* energy bound: integrator.energy_bound total is the energy-bounded integrator's, and needs
 * every energy the step exchanges to be logged. */
static sph_status check_energy_bound(const scene *s, sph_error *err)
{
    if (s->energy_bound == 0)
        return SPH_OK;
    if (s->integrator != INTEG_BOUNDED)
        return scene_fail_key(s, "integrator.energy_bound", err,
                              "total needs integrator.name: energy-bounded (the other "
                              "integrators have no energy bound)");
    if (s->nmotions > 0)
        return scene_fail_key(s, "integrator.energy_bound", err,
                              "total cannot be defined with boundary.motions: the moving "
                              "solids' work on each particle is not known to the bound");
    if (s->shifting != SHIFTING_NONE)
        return scene_fail_key(s, "integrator.energy_bound", err,
                              "total cannot be defined with scheme.shifting: the shift moves "
                              "particles after the step, outside its energy budget");
    return SPH_OK;
}

/* output layouts: float32 names only float64 fields, and says something precision does not. */
static sph_status check_output_layout(const scene *s, sph_error *err)
{
    static const char *const exact[] = {"id", "boundary", "neighbours", "surface"};
    if (s->nsingle_fields > 0 && s->out_single)
        return scene_fail_key(s, "output.single_fields", err, "given with output.precision: "
                              "single, which writes every float64 field as float32 already");
    for (int i = 0; i < s->nsingle_fields; i++)
        for (size_t k = 0; k < sizeof exact / sizeof exact[0]; k++)
            if (strcmp(s->single_fields[i], exact[k]) == 0)
                return scene_fail_key(s, "output.single_fields", err, "'%s' is an integer "
                                      "field (written exactly); only float64 fields can be "
                                      "single", exact[k]);
    return SPH_OK;
}

/* The density diffusion and the particle shifting are the wcsph scheme's. */
static sph_status check_diffusion_shifting(const scene *s, sph_error *err)
{
    if (s->shift_speed != SHIFT_SPEED_GLOBAL && s->shifting == SHIFTING_NONE)
        return scene_fail_key(s, "scheme.shifting_speed", err, "needs scheme.shifting: sun2017");
    if (s->background_pressure > 0.0 && !s->transport_velocity)
        return scene_fail_key(s, "scheme.background_pressure", err,
                              "needs scheme.transport_velocity: true");
    if (s->transport_velocity && s->scheme != SCHEME_WCSPH)
        return scene_fail_key(s, "scheme.transport_velocity", err, "needs scheme.name: wcsph");
    if (s->scheme == SCHEME_WCSPH)
        return SPH_OK;
    if (s->diffusion != DIFFUSION_MOLTENI)
        return scene_fail_key(s, "scheme.diffusion", err, "needs scheme.name: wcsph");
    if (s->shifting != SHIFTING_NONE)
        return scene_fail_key(s, "scheme.shifting", err, "needs scheme.name: wcsph");
    return SPH_OK;
}

/* The tension limit (fluid.pressure_floor, fluid.clamp_region) shapes the wcsph scheme's
 * clamp, so it needs both; the total energy bound's compressive energy knows only the clamp
 * at 0 on every particle. */
static sph_status check_pressure_clamp(const scene *s, sph_error *err)
{
    const char *key = s->pressure_floor != 0.0            ? "fluid.pressure_floor"
                      : s->clamp_region != CLAMP_REGION_ALL ? "fluid.clamp_region"
                                                            : NULL;
    if (!key)
        return SPH_OK;
    if (!s->clamp_pressure)
        return scene_fail_key(s, key, err, "needs fluid.clamp_negative_pressure: true");
    if (s->scheme != SCHEME_WCSPH)
        return scene_fail_key(s, key, err, "needs scheme.name: wcsph");
    if (s->energy_bound != 0)
        return scene_fail_key(s, key, err,
                              "not with integrator.energy_bound: total, whose compressive "
                              "energy takes the pressure clamped at 0 on every particle");
    return SPH_OK;
}

sph_status scene_finalize(scene *s, sph_error *err)
{
    scene_priv *pv = s->priv;
    sph_status st;
    if (!pv)
        return err_set(err, SPH_ERR_INPUT, "no scene is loaded");
    if ((st = check_required(s, pv, s->file, err)) || (st = check_domain(s, pv, err)) ||
        (st = normalise_planes(s, pv, err)) || (st = check_fluid(s, pv, err)))
        return st;
    for (int k = 0; k < s->nforces; k++) {
        const scene_force *f = &s->forces[k];
        char path[128];
        if ((st = check_stop(s, pv, &force_list, "physics.forces", k, f->start, f->stop, "",
                             err)))
            return st;
        if (f->kind == FORCE_SINE && !(f->frequency > 0.0)) {
            snprintf(path, sizeof path, "physics.forces.%d.frequency", k);
            return fail_at(s, &pv->item[LIST_FORCES][k][find_item_key(&force_list, "kind")],
                           path, err, "a sine force needs a frequency above 0");
        }
        if (f->kind == FORCE_RAMP && !(f->ramp_time > 0.0)) {
            snprintf(path, sizeof path, "physics.forces.%d.ramp_time", k);
            return fail_at(s, &pv->item[LIST_FORCES][k][find_item_key(&force_list, "kind")],
                           path, err, "a ramp force needs a ramp_time above 0");
        }
    }
    for (int k = 0; k < s->nobstacles; k++)
        if ((st = check_box(s, pv, &obstacle_list, "boundary.obstacles", k, &s->obstacles[k],
                            err)))
            return st;
    derive_lengths(s, pv);
    if ((st = scene_shapes_finalize(s, err)) || /* shapes: geometry.shapes, solids */
        (st = scene_files_finalize(s, err)))     /* fluid.files: read and checked */
        return st;
    if ((st = scene_motions_finalize(s, err))) /* motion: boundary.motions and their tables */
        return st;
    if ((st = check_obstacles_have_particles(s, pv, err)) || (st = check_probes(s, pv, err)))
        return st;
    derive_speeds(s, pv);
    if ((st = check_periodic(s, pv, err)) || (st = check_open(s, pv, err)) ||
        (st = check_diffusion_shifting(s, err)) || (st = check_energy_bound(s, err)) ||
        (st = check_pressure_clamp(s, err)) || /* the tension limit */
        (st = check_output_layout(s, err)))
        return st;
    derive_checks(s, pv);
    s->alpha_clamp_tol = 1e-9;
    return check_limits(s, pv, err);
}
