/* throughput: how fast one rank steps the 3D dam break at >= 100k particles.
 *
 * Prints, per configuration and thread count (medians over repeats):
 *   particle-steps / s / core        N * steps / wall / threads
 *   pair interactions / s / core     pairs evaluated by the density (force) pass in the timed
 *                                    steps / that pass's own timer / threads
 *   time share of every stage        sph_sim_stage_times, plus the untimed rest of a step
 *   2-thread speed-up                1-thread wall / T-thread wall, same invocation
 * and, once, the neighbour pairs per particle (a brute pass over the grid) and the bytes per
 * particle of three models (euler with no optional field, rk4, euler with every optional
 * field). Targets are printed next to the figures with PASS or MISS.
 *
 * The roofline figures (bench/roofline/hw_peak.c, built with -O3 -march=native): the core's
 * clock (a calibrated chain of dependent adds, and /proc/cpuinfo's figure next to it), its
 * double-precision peak on one thread (a multiply-add kernel over independent
 * accumulators), its memory bandwidth on one thread (a STREAM triad, 24 bytes an element),
 * and for each pass the flops of one pair interaction counted from the pair functions
 * (pair_flops below), the GFLOP/s per core the pass reaches, its fraction of the peak, the
 * cycles per pair and the arithmetic intensity (the pass's flops over the bytes of the
 * resident particle state, which the pass reads at least once: an upper bound on the
 * intensity). --scheme wcsph runs the weakly-compressible scheme instead of the graphics
 * one; the dimension is the scene's.
 *
 * Every timed run builds a fresh simulation from the same scene and overrides, so each
 * thread count starts from the identical initial state; the final positions and velocities
 * are hashed and compared across runs (the library promises bit-identical results for any
 * thread count, so a mismatch is reported as a failure).
 *
 * Pair counts: the density pass evaluates W for every (i, j) with r^2 < support^2 of the
 * density kernel, self pair included; the force pass evaluates the pair body for every
 * j != i with 0 < r^2 < support^2 (largest support). Both are counted on the grid the step
 * itself uses (cells_neighbour_ranges), at the start and the end of the timed window of the
 * first run, and the mean is taken as the per-pass count (the dam break hardly changes its
 * neighbour structure in tens of steps). An integrator that asks for rates s times per step
 * runs both passes s times. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <malloc.h>

#include "base/comm.h"
#include "base/simd.h"
#include "hw_peak.h"
#include "state.h"
#include "step/rates.h"
#include "sph/sph.h"

/* Row ranges cells_neighbour_ranges may write (its stencil depends on the cell size). */
#ifdef CELLS_MAX_RANGES
#define BENCH_MAX_RANGES CELLS_MAX_RANGES
#else
#define BENCH_MAX_RANGES 9
#endif

#define MAX_THREADS_LIST 16
#define MAX_THREADS_LIST_T 1024 /* threads per run: the list's entries are bounded here */
#define MAX_CONFIGS 3
#define MIN_PARTICLES 100000
#define DEFAULT_SPACING 0.0085
#define LARGE_SCENE "drivers/scenes/dam_break_3d_large.yaml"

static const double TARGET_PSTEPS = 1.5e6; /* particle-steps / s / core */
static const double TARGET_BYTES = 200.0;  /* bytes / particle, no optional field */
static const double TARGET_SPEEDUP = 1.7;  /* 2 threads over 1 */

/* ---------------------------------------------------------------- configurations */

typedef struct bench_config {
    const char *name;
    const char *label;
    const char *integrator;
    int optional; /* xsph, internal energy and surface all on */
    int rates_per_step;
} bench_config;

static const bench_config CONFIGS[MAX_CONFIGS] = {
    {"euler", "euler, no optional field", "euler", 0, 1},
    {"rk4", "rk4, no optional field", "rk4", 0, 4},
    {"euler_all", "euler, xsph + internal energy + surface", "euler", 1, 1},
};

static const bench_config *find_config(const char *name)
{
    for (int i = 0; i < MAX_CONFIGS; i++)
        if (strcmp(CONFIGS[i].name, name) == 0)
            return &CONFIGS[i];
    return NULL;
}

/* ---------------------------------------------------------------- options */

typedef struct bench_opts {
    long steps, warmup;
    int repeats;
    const char *csv;
    double spacing; /* 0: the scene's own (or the fallback's) */
    int threads[MAX_THREADS_LIST];
    int nthreads;
    const char *scene; /* NULL: look for the large scene next to the sources, else built-in */
    const bench_config *timed[MAX_CONFIGS];
    int ntimed;
    int wcsph; /* --scheme wcsph */
    int isa;   /* --isa: the cap on the pair loops' instruction set (base/simd.h); -1 none */
} bench_opts;

static int g_wcsph; /* the scheme the simulations are built with (--scheme) */

static void usage(FILE *f)
{
    fprintf(f,
            "usage: bench_throughput [--steps N] [--warmup W] [--repeats R] [--csv FILE]\n"
            "                        [--spacing S] [--threads LIST] [--scene FILE|builtin]\n"
            "                        [--configs LIST]\n"
            "  --steps N      timed steps per run (default 20)\n"
            "  --warmup W     untimed steps before them (default 3)\n"
            "  --repeats R    runs per configuration and thread count; medians reported (3)\n"
            "  --csv FILE     one row per (config, threads, repeat) (bench_throughput.csv)\n"
            "  --spacing S    override fluid.spacing, m\n"
            "  --threads LIST comma-separated thread counts (default 1,2)\n"
            "  --scene FILE   scene file (default: " LARGE_SCENE " if present, else the\n"
            "                 built-in dam break with fluid.spacing reduced to >= %d particles)\n"
            "  --configs LIST timed configurations among euler, rk4, euler_all (default euler);\n"
            "                 bytes per particle are reported for all three regardless\n"
            "  --scheme S     graphics (default: Mueller kernels) or wcsph (Wendland C2,\n"
            "                 continuity with delta-SPH, artificial viscosity; a scene of the\n"
            "                 wcsph scheme keeps its own settings)\n"
            "  --isa I        the pair loops' widest instruction set: base (the x86-64\n"
            "                 baseline), avx2 or avx512 (default: the library's, avx2)\n",
            MIN_PARTICLES);
}

static int parse_long(const char *s, long lo, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo)
        return 0;
    *out = v;
    return 1;
}

static int parse_opts(int argc, char **argv, bench_opts *o)
{
    memset(o, 0, sizeof *o);
    o->isa = -1; /* the library's own choice */
    o->steps = 20;
    o->warmup = 3;
    o->repeats = 3;
    o->csv = "bench_throughput.csv";
    o->threads[0] = 1;
    o->threads[1] = 2;
    o->nthreads = 2;
    o->timed[0] = &CONFIGS[0];
    o->ntimed = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            exit(0);
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "bench_throughput: %s: missing value\n", a);
            return 0;
        }
        const char *v = argv[++i];
        long l;
        if (strcmp(a, "--steps") == 0 && parse_long(v, 1, &l))
            o->steps = l;
        else if (strcmp(a, "--warmup") == 0 && parse_long(v, 0, &l))
            o->warmup = l;
        else if (strcmp(a, "--repeats") == 0 && parse_long(v, 1, &l) && l <= 1000)
            o->repeats = (int)l;
        else if (strcmp(a, "--csv") == 0)
            o->csv = v;
        else if (strcmp(a, "--scene") == 0)
            o->scene = v;
        else if (strcmp(a, "--scheme") == 0 && (strcmp(v, "graphics") == 0 ||
                                                strcmp(v, "wcsph") == 0))
            o->wcsph = strcmp(v, "wcsph") == 0;
        else if (strcmp(a, "--isa") == 0 && (strcmp(v, "base") == 0 || strcmp(v, "avx2") == 0 ||
                                             strcmp(v, "avx512") == 0))
            o->isa = strcmp(v, "base") == 0 ? SIMD_BASE : strcmp(v, "avx2") == 0 ? SIMD_AVX2
                                                                                 : SIMD_AVX512;
        else if (strcmp(a, "--spacing") == 0) {
            char *end;
            o->spacing = strtod(v, &end);
            if (end == v || *end || !(o->spacing > 0)) {
                fprintf(stderr, "bench_throughput: --spacing %s: not a positive number\n", v);
                return 0;
            }
        } else if (strcmp(a, "--threads") == 0) {
            o->nthreads = 0;
            char buf[256];
            snprintf(buf, sizeof buf, "%s", v);
            for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
                if (o->nthreads >= MAX_THREADS_LIST || !parse_long(t, 1, &l) || l > 1024) {
                    fprintf(stderr, "bench_throughput: --threads %s: bad list\n", v);
                    return 0;
                }
                o->threads[o->nthreads++] = (int)l;
            }
            if (o->nthreads == 0) {
                fprintf(stderr, "bench_throughput: --threads %s: empty list\n", v);
                return 0;
            }
        } else if (strcmp(a, "--configs") == 0) {
            o->ntimed = 0;
            char buf[256];
            snprintf(buf, sizeof buf, "%s", v);
            for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
                const bench_config *c = find_config(t);
                if (!c || o->ntimed >= MAX_CONFIGS) {
                    fprintf(stderr, "bench_throughput: --configs %s: unknown or repeated '%s'\n",
                            v, t);
                    return 0;
                }
                o->timed[o->ntimed++] = c;
            }
            if (o->ntimed == 0) {
                fprintf(stderr, "bench_throughput: --configs %s: empty list\n", v);
                return 0;
            }
        } else {
            fprintf(stderr, "bench_throughput: bad option or value: %s %s\n", a, v);
            return 0;
        }
    }
    return 1;
}

/* ---------------------------------------------------------------- machine */

static void cpu_model(char *out, size_t len)
{
    snprintf(out, len, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) != 0)
            continue;
        const char *p = strchr(line, ':');
        if (!p)
            continue;
        p++;
        while (*p == ' ' || *p == '\t')
            p++;
        snprintf(out, len, "%s", p);
        size_t n = strlen(out);
        while (n > 0 && isspace((unsigned char)out[n - 1]))
            out[--n] = '\0';
        break;
    }
    fclose(f);
}

/* CPU seconds the whole machine spent busy (steal included: the host took it) since boot. */
static double machine_busy_seconds(void)
{
    FILE *f = fopen("/proc/stat", "r");
    if (!f)
        return NAN;
    unsigned long long u = 0, ni = 0, sy = 0, id = 0, io = 0, irq = 0, sirq = 0, st = 0;
    int got = fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &u, &ni, &sy, &id, &io,
                     &irq, &sirq, &st);
    fclose(f);
    if (got < 4)
        return NAN;
    return (double)(u + ni + sy + irq + sirq + st) / (double)sysconf(_SC_CLK_TCK);
}

static double own_cpu_seconds(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static void set_threads(int t)
{
#ifdef _OPENMP
    omp_set_num_threads(t);
#else
    (void)t;
#endif
}

/* ---------------------------------------------------------------- building a simulation */

static char g_scene_path[2048]; /* "" = built-in default scene */

static sph_status set_key(sph_sim *sim, const char *key, const char *value)
{
    sph_status st = sph_sim_set(sim, key, value);
    if (st != SPH_OK)
        fprintf(stderr, "bench_throughput: --set %s=%s: %s\n", key, value, sph_sim_error(sim));
    return st;
}

/* A fresh, initialised simulation of `cfg` at `spacing` (0 = the scene's). NULL on error
 * (message printed). */
static sph_sim *build_sim(const bench_config *cfg, double spacing, long run_steps)
{
    sph_sim *sim = NULL;
    if (sph_sim_create(&sim) != SPH_OK) {
        fprintf(stderr, "bench_throughput: out of memory\n");
        return NULL;
    }
    sph_status st = g_scene_path[0] ? sph_sim_load_scene_file(sim, g_scene_path)
                                    : sph_sim_load_default_scene(sim);
    if (st != SPH_OK) {
        fprintf(stderr, "bench_throughput: %s\n", sph_sim_error(sim));
        sph_sim_destroy(sim);
        return NULL;
    }
    /* The graphics scheme (Müller kernels) with about 30 neighbours per particle in 3D. */
    const char *gkeys[][2] = {
        {"kernel.density", "poly6"},
        {"kernel.pressure", "spiky"},
        {"kernel.viscosity", "viscosity"},
        {"kernel.colour", "poly6"},
        {"kernel.h_factor", "2.0"},
        {"integrator.name", cfg->integrator},
        {"physics.xsph", cfg->optional ? "true" : "false"},
        {"physics.internal_energy", cfg->optional ? "true" : "false"},
        {"physics.surface", cfg->optional ? "true" : "false"},
    };
    /* The weakly-compressible scheme as drivers/scenes/dam_break_2d_wcsph.yaml runs it, on a
     * scene of the graphics scheme (a wcsph scene keeps its own keys). */
    const char *wkeys[][2] = {
        {"scheme.name", "wcsph"},           {"scheme.kernel", "wendland_c2"},
        {"kernel.h_factor", "1.3"},         {"scheme.density", "continuity"},
        {"scheme.delta", "0.1"},            {"scheme.artificial_viscosity", "0.1"},
        {"fluid.viscosity", "0"},           {"integrator.adaptive", "true"},
        {"integrator.cfl", "0.2"},          {"integrator.name", cfg->integrator},
        {"physics.xsph", cfg->optional ? "true" : "false"},
        {"physics.internal_energy", cfg->optional ? "true" : "false"},
        {"physics.surface", cfg->optional ? "true" : "false"},
    };
    const int wc_scene = sim->sc.scheme == SCHEME_WCSPH;
    const size_t nk = g_wcsph ? (wc_scene ? 0 : sizeof wkeys / sizeof wkeys[0])
                              : sizeof gkeys / sizeof gkeys[0];
    for (size_t k = 0; k < nk && st == SPH_OK; k++)
        st = g_wcsph ? set_key(sim, wkeys[k][0], wkeys[k][1])
                     : set_key(sim, gkeys[k][0], gkeys[k][1]);
    for (size_t k = 9; g_wcsph && wc_scene && k < sizeof wkeys / sizeof wkeys[0] && st == SPH_OK;
         k++)
        st = set_key(sim, wkeys[k][0], wkeys[k][1]); /* the configuration's own keys */
    /* XSPH runs only with eps > 0; the seed's runs use 0.4. */
    if (st == SPH_OK && cfg->optional && !(sim->sc.xsph_eps > 0))
        st = set_key(sim, "physics.xsph_eps", "0.4");
    if (st == SPH_OK && spacing > 0 && spacing != sim->sc.spacing) {
        /* dt scaled with the spacing, so the sound CFL number stays the scene's */
        char buf[64], dtb[64];
        snprintf(buf, sizeof buf, "%.17g", spacing);
        snprintf(dtb, sizeof dtb, "%.17g", sim->sc.dt * spacing / sim->sc.spacing);
        st = set_key(sim, "fluid.spacing", buf);
        if (st == SPH_OK)
            st = set_key(sim, "integrator.dt", dtb);
    }
    if (st != SPH_OK) {
        sph_sim_destroy(sim);
        return NULL;
    }
    sph_run_options opt = {NULL, run_steps, 0, 0, 0};
    if (sph_sim_init(sim, &opt, NULL) != SPH_OK) {
        fprintf(stderr, "bench_throughput: init: %s\n", sph_sim_error(sim));
        sph_sim_destroy(sim);
        return NULL;
    }
    return sim;
}

/* ---------------------------------------------------------------- pair counts */

typedef struct pair_counts {
    double density; /* kernel evaluations of one density pass */
    double force;   /* pair bodies of one force pass */
    double checked; /* distance checks of one pass */
} pair_counts;

/* Brute pass over the grid as the step uses it. Sorts first (canonical order, so the run
 * continues bit-identically) so that the grid matches the current positions. */
static int count_pairs(sph_sim *sim, pair_counts *pc)
{
    if (rates_density_only(sim) != SPH_OK) {
        fprintf(stderr, "bench_throughput: %s\n", sph_sim_error(sim));
        return 0;
    }
    const cells_grid *g = &sim->grid;
    const int dim = sim->sc.dim;
    const double *x = fields_data(&sim->reg, sim->f.pos);
    const double sd2 = sim->model.kd.support2, sf2 = sim->model.support * sim->model.support;
    unsigned long long nd = 0, nf = 0, nc = 0;
#pragma omp parallel for schedule(dynamic, 32) reduction(+ : nd, nf, nc)
    for (size_t c = 0; c < g->ncells; c++) {
        const uint32_t cb = g->start[c], ce = g->start[c + 1];
        if (cb == ce)
            continue;
        uint32_t rb[BENCH_MAX_RANGES], re[BENCH_MAX_RANGES];
        const int nr = cells_neighbour_ranges(g, c, rb, re);
        for (uint32_t i = cb; i < ce; i++)
            for (int r = 0; r < nr; r++)
                for (uint32_t j = rb[r]; j < re[r]; j++) {
                    double r2 = 0.0;
                    for (int k = 0; k < dim; k++) {
                        double d = x[(size_t)i * dim + k] - x[(size_t)j * dim + k];
                        r2 += d * d;
                    }
                    nc++;
                    if (r2 < sd2)
                        nd++;
                    if (j != i && r2 > 0.0 && r2 < sf2)
                        nf++;
                }
    }
    pc->density = (double)nd;
    pc->force = (double)nf;
    pc->checked = (double)nc;
    return 1;
}

/* FNV-1a over positions and velocities, in the library's particle order. */
static uint64_t state_hash(const sph_sim *sim)
{
    uint64_t h = 1469598103934665603ull;
    const size_t nd = sim->reg.n * (size_t)sim->sc.dim;
    const int ids[2] = {sim->f.pos, sim->f.vel};
    for (int f = 0; f < 2; f++) {
        const unsigned char *p = fields_data(&sim->reg, ids[f]);
        for (size_t b = 0; b < nd * sizeof(double); b++) {
            h ^= p[b];
            h *= 1099511628211ull;
        }
    }
    return h;
}

/* ---------------------------------------------------------------- flops and memory */

/* Flops of one pair interaction, counted from the pair functions and the loops that call
 * them (each +, -, *, / and sqrt one flop; comparisons and branches none; D the dimension):
 * - the distance (physics/gather.inc): D differences, D squares, D - 1 sums: 3D - 1;
 * - graphics force pair (schemes/graphics_loops.inc, the spiky/viscosity fast path): sqrt
 *   1, h - r 1, spiky dW/dr / r 3, phys_pressure_factor 4, the pressure sum 2D; with
 *   viscosity phys_viscosity_factor 3 and (v_j - v_i) fv summed 3D:
 *   3D 35 (23 without viscosity), 2D 27 (18);
 * - wcsph force pair (schemes/wcsph_loops.inc, Wendland C2): sqrt 1, phys_wendland_dwdr_r 5,
 *   (v_i - v_j) . dx 3D, phys_wc_accel_factor 4, the sum 2D; continuity 3; delta-SPH
 *   g . dx 2D and phys_delta_diffusion with its sum 8; Monaghan's Pi 7 (approaching pairs
 *   only; counted for every pair, so the figure is an upper bound by 7 flops a receding
 *   pair): 3D 57, 2D 47 with all three;
 * - density pair (physics/density_loops.inc, poly6): h^2 - r^2 1, cw d^3 3, m_j W and the
 *   sum 2: 3D 14, 2D 11. */
static int pair_flops_force(const sph_sim *sim)
{
    const int D = sim->sc.dim;
    int f = 3 * D - 1;
    if (sim->sc.scheme == SCHEME_WCSPH) {
        f += 1 + 5 + 3 * D + 4 + 2 * D;
        if (sim->model.continuity)
            f += 3 + (sim->sc.delta > 0 ? 2 * D + 8 : 0);
        if (sim->sc.av_alpha > 0)
            f += 7;
    } else {
        f += 1 + 1 + 3 + 4 + 2 * D;
        if (sim->model.viscosity)
            f += 3 + 3 * D;
    }
    return f;
}

/* 0 when the scene has no summation density pass (wcsph with the continuity density). */
static int pair_flops_density(const sph_sim *sim)
{
    return sim->model.summation ? 3 * sim->sc.dim - 1 + 6 : 0;
}

/* Bytes the heap holds now (glibc: arena chunks in use and mmapped blocks). */
static double heap_bytes(void)
{
    struct mallinfo2 mi = mallinfo2();
    return (double)mi.uordblks + (double)mi.hblkhd;
}

/* ---------------------------------------------------------------- statistics */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(const double *v, int n)
{
    double *t = malloc((size_t)n * sizeof *t);
    if (!t)
        return v[0];
    memcpy(t, v, (size_t)n * sizeof *t);
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    double m = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    free(t);
    return m;
}

/* ---------------------------------------------------------------- one timed run */

typedef struct run_result {
    double wall;                /* s, timed steps */
    double stage[SIM_T_COUNT]; /* s, timed steps */
    double other;              /* wall minus the stages: checks, emitters, bookkeeping */
    double foreign;            /* share of the machine's cores busy with other work */
    double heap_pp;            /* heap bytes per particle after the warm-up (the first run) */
    uint64_t hash;
    /* CPU time of the timed steps, which descheduling by other processes does not inflate:
     * the whole process's, and thread 0's against the mean of the others' (with
     * OMP_WAIT_POLICY=passive a waiting thread sleeps, so their difference is the work
     * thread 0 did alone: the serial part) */
    double cpu, cpu_t0, cpu_rest;
} run_result;

/* CPU seconds of each thread of the team so far, by thread number (t[] has threads slots). */
static void thread_cpu_seconds(int threads, double *t)
{
    for (int k = 0; k < threads; k++)
        t[k] = NAN;
#pragma omp parallel num_threads(threads)
    {
        int k = 0;
#ifdef _OPENMP
        k = omp_get_thread_num();
#endif
        struct timespec ts;
        if (k < threads && clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0)
            t[k] = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    }
}

static int timed_run(const bench_opts *o, const bench_config *cfg, double spacing, int threads,
                     int count, pair_counts *pc0, pair_counts *pc1, run_result *res)
{
    set_threads(threads);
    const double heap0 = heap_bytes();
    sph_sim *sim = build_sim(cfg, spacing, o->warmup + o->steps);
    if (!sim)
        return 0;
    int ok = 1;
    for (long s = 0; s < o->warmup && ok; s++)
        if (sph_sim_step(sim) != SPH_OK) {
            fprintf(stderr, "bench_throughput: warm-up step %ld: %s\n", s, sph_sim_error(sim));
            ok = 0;
        }
    res->heap_pp = (heap_bytes() - heap0) / (double)sph_sim_particle_count(sim);
    if (ok && count)
        ok = count_pairs(sim, pc0);
    double t0[SIM_T_COUNT], t1[SIM_T_COUNT], tc0[MAX_THREADS_LIST_T], tc1[MAX_THREADS_LIST_T];
    if (ok) {
        sph_sim_stage_times(sim, t0, NULL, SIM_T_COUNT);
        thread_cpu_seconds(threads, tc0);
        const double b0 = machine_busy_seconds(), c0 = own_cpu_seconds();
        double w0 = now_seconds();
        for (long s = 0; s < o->steps && ok; s++)
            if (sph_sim_step(sim) != SPH_OK) {
                fprintf(stderr, "bench_throughput: step %ld (%d threads): %s\n",
                        o->warmup + s, threads, sph_sim_error(sim));
                ok = 0;
            }
        res->wall = now_seconds() - w0;
        const double b1 = machine_busy_seconds(), c1 = own_cpu_seconds();
        thread_cpu_seconds(threads, tc1);
        res->cpu = c1 - c0;
        res->cpu_t0 = tc1[0] - tc0[0];
        double rest = 0.0;
        for (int k = 1; k < threads; k++)
            rest += tc1[k] - tc0[k];
        res->cpu_rest = threads > 1 ? rest / (threads - 1) : NAN;
        sph_sim_stage_times(sim, t1, NULL, SIM_T_COUNT);
        const long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
        res->foreign = ((b1 - b0) - (c1 - c0)) / (res->wall * (double)(ncpu > 0 ? ncpu : 1));
        if (!(res->foreign > 0))
            res->foreign = 0.0; /* tick granularity can make it slightly negative */
    }
    if (ok) {
        double sum = 0.0;
        for (int k = 0; k < SIM_T_COUNT; k++) {
            res->stage[k] = t1[k] - t0[k];
            sum += res->stage[k];
        }
        res->other = res->wall - sum;
        res->hash = state_hash(sim);
        if (count)
            ok = count_pairs(sim, pc1);
    }
    sph_sim_destroy(sim);
    return ok;
}

/* ---------------------------------------------------------------- main */

static const char *verdict(int pass) { return pass ? "PASS" : "MISS"; }

static void csv_text(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

int main(int argc, char **argv)
{
    bench_opts o;
    if (!parse_opts(argc, argv, &o)) {
        usage(stderr);
        return 2;
    }
    g_wcsph = o.wcsph;

    int procs = 1;
#ifdef _OPENMP
    procs = omp_get_num_procs();
#else
    for (int i = 0; i < o.nthreads; i++)
        if (o.threads[i] != 1) {
            fprintf(stderr, "bench_throughput: built without OpenMP; only --threads 1 runs\n");
            return 2;
        }
#endif
    long nproc = sysconf(_SC_NPROCESSORS_ONLN);
    char model[256];
    cpu_model(model, sizeof model);

    /* The scene: --scene, else the large dam break next to the sources, else built-in. */
    int fallback = 0;
    if (o.scene && strcmp(o.scene, "builtin") == 0)
        g_scene_path[0] = '\0';
    else if (o.scene) {
        if (access(o.scene, R_OK) != 0) {
            fprintf(stderr, "bench_throughput: --scene %s: %s\n", o.scene, strerror(errno));
            return 2;
        }
        snprintf(g_scene_path, sizeof g_scene_path, "%s", o.scene);
    } else {
        /* __FILE__ is bench/throughput.c under the source root in a CMake build. */
        char root[1536];
        snprintf(root, sizeof root, "%s", __FILE__);
        char *slash = strrchr(root, '/');
        if (slash)
            *slash = '\0';
        slash = strrchr(root, '/');
        if (slash)
            *slash = '\0';
        snprintf(g_scene_path, sizeof g_scene_path, "%s/%s", slash ? root : ".", LARGE_SCENE);
        if (access(g_scene_path, R_OK) != 0)
            g_scene_path[0] = '\0';
    }
    if (!g_scene_path[0])
        fallback = 1;

    /* Fix the spacing once: the built-in scene is refined until it holds enough particles. */
    double spacing = o.spacing;
    if (fallback && spacing == 0)
        spacing = DEFAULT_SPACING;
    set_threads(o.threads[o.nthreads - 1]);
    sph_sim *probe = NULL;
    for (int attempt = 0;; attempt++) {
        probe = build_sim(&CONFIGS[0], spacing, 1);
        if (!probe)
            return 2;
        size_t n = sph_sim_particle_count(probe);
        if (n >= MIN_PARTICLES || !fallback || o.spacing > 0 || attempt >= 4)
            break;
        double sp = probe->sc.spacing;
        spacing = sp * cbrt((double)n / (double)MIN_PARTICLES) * 0.995;
        sph_sim_destroy(probe);
    }
    const size_t N = sph_sim_particle_count(probe);
    spacing = probe->sc.spacing;
    if (comm_size() != 1) {
        if (comm_rank() == 0)
            fprintf(stderr, "bench_throughput: measures one rank; run it without mpiexec\n");
        sph_sim_destroy(probe);
        return 2;
    }

    printf("libsph %s throughput benchmark\n", sph_version());
    printf("machine  : %s, nproc %ld (OpenMP procs %d), ranks %d\n", model, nproc, procs,
           comm_size());
    if (o.isa >= 0)
        simd_set_cap(o.isa);
    printf("pair loop: %s instructions (the widest this CPU has up to the cap: avx2, or --isa)\n",
           simd_level_name(simd_level()));
    printf("threads  :");
    for (int i = 0; i < o.nthreads; i++)
        printf(" %d", o.threads[i]);
    printf("%s\n", (long)o.threads[o.nthreads - 1] > nproc ? "  (more threads than cores)" : "");
    printf("scene    : %s (%s), spacing %.6g m, N %zu%s\n",
           g_scene_path[0] ? g_scene_path : "built-in default", sph_sim_scene_name(probe),
           spacing, N, N >= MIN_PARTICLES ? "" : "  (below 100k: MISS)");
    if (probe->sc.scheme == SCHEME_WCSPH)
        printf("kernels  : wcsph, every sum %s; h %.6g m, support %.6g m, grid %dx%dx%d cells\n",
               scene_kernel_name(probe->sc.k_scheme), probe->model.kd.h, probe->model.support,
               probe->grid.n[0], probe->grid.n[1], probe->grid.n[2]);
    else
        printf("kernels  : density %s, pressure %s, viscosity %s; h %.6g m, support %.6g m, "
               "grid %dx%dx%d cells\n",
               scene_kernel_name(probe->sc.k_density), scene_kernel_name(probe->sc.k_pressure),
               scene_kernel_name(probe->sc.k_viscosity), probe->model.kd.h,
               probe->model.support, probe->grid.n[0], probe->grid.n[1], probe->grid.n[2]);
    printf("physics  : viscosity %s (mu %g Pa s), stiffness %g, rest density %g, dt %g s%s\n",
           probe->model.viscosity ? "on" : "off", probe->sc.viscosity, probe->sc.stiffness,
           probe->sc.rest_density, probe->sc.dt, probe->sc.adaptive ? " (adaptive)" : "");
    printf("run      : %ld timed steps after %ld warm-up, %d repeats, write_outputs 0, medians\n\n",
           o.steps, o.warmup, o.repeats);
    const char *stage_names[SIM_T_COUNT];
    sph_sim_stage_times(probe, NULL, stage_names, SIM_T_COUNT);
    const int fl_force = pair_flops_force(probe), fl_dens = pair_flops_density(probe);
    const int dim = probe->sc.dim;
    const char *scheme = probe->sc.scheme == SCHEME_WCSPH ? "wcsph" : "graphics";
    sph_sim_destroy(probe);

    /* The core's limits, on this thread, before any timed run. */
    double sink_fma = 0.0, sink_triad = 0.0;
    const double ghz = hw_clock_ghz_measured(300), ghz_info = hw_clock_ghz_cpuinfo();
    const double clock_ghz = ghz > 0 ? ghz : ghz_info;
    const double peak = hw_fma_peak_gflops(300, &sink_fma);
    const double peak_base = hw_fma_peak_gflops_baseline(300, &sink_fma);
    const double triad = hw_triad_gbs(1L << 23, 30, &sink_triad);
    /* The clock with every thread of each count measuring at once (the lowest of the
     * team): a lower figure at T threads than at 1 is a per-core loss no code change can
     * remove (turbo shared by the busy cores). */
    double clock_team[MAX_THREADS_LIST];
    for (int ti = 0; ti < o.nthreads; ti++) {
        const int T = o.threads[ti];
        double lo = INFINITY;
#pragma omp parallel num_threads(T) reduction(min : lo)
        lo = hw_clock_ghz_measured(300);
        clock_team[ti] = lo;
        printf("clock    : %.3f GHz, the lowest of %d threads measuring at once\n", lo, T);
    }
    printf("core     : clock %.3f GHz measured (dependent integer adds), %.3f GHz in "
           "/proc/cpuinfo; peak %.2f GFLOP/s (multiply-add, one thread, -march=native), "
           "%.2f GFLOP/s with the library's flags; triad %.2f GB/s (one thread, 3 x 64 MiB)%s\n",
           ghz, ghz_info, peak, peak_base, triad, sink_fma + sink_triad == 0.0 ? " " : "");
    printf("pairs    : %s %dD, %d flops a force pair, %d a density pair%s (without the "
           "optional fields)\n\n",
           scheme, dim, fl_force, fl_dens, fl_dens ? "" : " (no density pass)");

    /* Bytes per particle of the three models (no stepping needed). */
    size_t bytes[MAX_CONFIGS];
    printf("bytes per particle (fields + permutation scratch + grid indices):\n");
    for (int c = 0; c < MAX_CONFIGS; c++) {
        sph_sim *s = build_sim(&CONFIGS[c], spacing, 1);
        if (!s)
            return 2;
        bytes[c] = sph_sim_bytes_per_particle(s);
        printf("  %-10s %-42s %5zu B", CONFIGS[c].name, CONFIGS[c].label, bytes[c]);
        if (c == 0)
            printf("   target <= %.0f  %s", TARGET_BYTES, verdict((double)bytes[c] <= TARGET_BYTES));
        printf("\n");
        sph_sim_destroy(s);
    }
    printf("\n");

    FILE *csv = fopen(o.csv, "w");
    if (!csv) {
        fprintf(stderr, "bench_throughput: cannot write %s: %s\n", o.csv, strerror(errno));
        return 2;
    }
    fprintf(csv, "config,threads,repeat,ranks,n_particles,steps,warmup,spacing_m,wall_s,"
                 "particle_steps_per_s_per_core,pairs_per_particle,density_pairs_per_step,"
                 "force_pairs_per_step,density_pairs_per_s_per_core,force_pairs_per_s_per_core");
    for (int k = 0; k < SIM_T_COUNT; k++)
        fprintf(csv, ",t_%s_s", stage_names[k]);
    fprintf(csv, ",t_other_s,foreign_load,bytes_per_particle,speedup_vs_1thread,hash_match,"
                 "machine,nproc");
    fprintf(csv, ",scheme,dim,clock_ghz,clock_ghz_cpuinfo,peak_gflops,triad_gbs,"
                 "flops_per_density_pair,flops_per_force_pair,density_gflops_per_core,"
                 "force_gflops_per_core,density_peak_fraction,force_peak_fraction,"
                 "cycles_per_density_pair,cycles_per_force_pair,density_flops_per_byte,"
                 "force_flops_per_byte,heap_bytes_per_particle,peak_gflops_baseline,"
                 "force_baseline_fraction,cpu_s,particle_steps_per_cpu_s,cpu_thread0_s,"
                 "cpu_other_threads_s,serial_fraction_cpu,clock_ghz_team\n");

    int all_ok = 1, failed = 0;
    for (int ci = 0; ci < o.ntimed && !failed; ci++) {
        const bench_config *cfg = o.timed[ci];
        int cidx = (int)(cfg - CONFIGS);
        const int R = o.repeats;
        run_result *res = calloc((size_t)(o.nthreads * R), sizeof *res);
        if (!res)
            return 1;
        pair_counts pc0 = {0, 0, 0}, pc1 = {0, 0, 0};
        for (int ti = 0; ti < o.nthreads && !failed; ti++)
            for (int r = 0; r < R && !failed; r++) {
                int first = ti == 0 && r == 0;
                if (!timed_run(&o, cfg, spacing, o.threads[ti], first, &pc0, &pc1,
                               &res[ti * R + r]))
                    failed = 1;
            }
        if (failed) {
            free(res);
            break;
        }
        const double rps = cfg->rates_per_step;
        const double dens = 0.5 * (pc0.density + pc1.density);
        const double forc = 0.5 * (pc0.force + pc1.force);
        const double chk = 0.5 * (pc0.checked + pc1.checked);
        const double ppp = forc / (double)N;
        const uint64_t ref = res[0].hash;
        int hash_ok = 1;
        for (int k = 0; k < o.nthreads * R; k++)
            hash_ok &= res[k].hash == ref;

        printf("config %s (%s), %d pass pair(s) per step\n", cfg->name, cfg->label, (int)rps);
        printf("  neighbours: %.2f pairs per particle within support (self excluded; start %.2f, "
               "end %.2f)\n",
               ppp, pc0.force / (double)N, pc1.force / (double)N);
        printf("  per pass  : %.4g density kernel evaluations, %.4g force pairs, %.4g distance "
               "checks (%.1f %% within support)\n",
               dens, forc, chk, 100.0 * dens / chk);

        double med_wall[MAX_THREADS_LIST], med_ps[MAX_THREADS_LIST];
        double med_stage[MAX_THREADS_LIST][SIM_T_COUNT + 1];
        double med_dr[MAX_THREADS_LIST], med_fr[MAX_THREADS_LIST], med_fg[MAX_THREADS_LIST];
        double *tmp = malloc((size_t)R * sizeof *tmp);
        if (!tmp)
            return 1;
        for (int ti = 0; ti < o.nthreads; ti++) {
            const int T = o.threads[ti];
            const run_result *rr = res + ti * R;
            for (int r = 0; r < R; r++)
                tmp[r] = rr[r].wall;
            med_wall[ti] = median(tmp, R);
            for (int r = 0; r < R; r++)
                tmp[r] = (double)N * (double)o.steps / rr[r].wall / T;
            med_ps[ti] = median(tmp, R);
            for (int k = 0; k <= SIM_T_COUNT; k++) {
                for (int r = 0; r < R; r++)
                    tmp[r] = k < SIM_T_COUNT ? rr[r].stage[k] : rr[r].other;
                med_stage[ti][k] = median(tmp, R);
            }
            for (int r = 0; r < R; r++)
                tmp[r] = dens * rps * (double)o.steps / rr[r].stage[SIM_T_DENSITY] / T;
            med_dr[ti] = median(tmp, R);
            for (int r = 0; r < R; r++)
                tmp[r] = forc * rps * (double)o.steps / rr[r].stage[SIM_T_FORCES] / T;
            med_fr[ti] = median(tmp, R);
            for (int r = 0; r < R; r++)
                tmp[r] = rr[r].foreign;
            med_fg[ti] = median(tmp, R);
        }
        free(tmp);
        int one = -1, two = -1;
        for (int ti = 0; ti < o.nthreads; ti++) {
            if (o.threads[ti] == 1 && one < 0)
                one = ti;
            if (o.threads[ti] == 2 && two < 0)
                two = ti;
        }

        printf("  %7s %9s %9s %14s %14s %14s  time share %%:", "threads", "wall s", "s/step",
               "p-steps/s/core", "dens pairs/s/c", "force pairs/s/c");
        for (int k = 0; k < SIM_T_COUNT; k++)
            printf(" %s", stage_names[k]);
        printf(" other | load from others %%\n");
        for (int ti = 0; ti < o.nthreads; ti++) {
            printf("  %7d %9.3f %9.4f %14.4g %14.4g %14.4g  ", o.threads[ti], med_wall[ti],
                   med_wall[ti] / (double)o.steps, med_ps[ti], med_dr[ti], med_fr[ti]);
            for (int k = 0; k <= SIM_T_COUNT; k++)
                printf(" %.1f", 100.0 * med_stage[ti][k] / med_wall[ti]);
            printf(" | %.0f\n", 100.0 * med_fg[ti]);
        }
        /* Other work on the cores this run needs: a preempted thread stalls every barrier,
         * so the multi-thread figures then fall far below what the code does. */
        for (int ti = 0; ti < o.nthreads; ti++) {
            const double busy = med_fg[ti] * (double)nproc, free_cores = (double)(nproc - o.threads[ti]);
            if (busy > free_cores + 0.05 * (double)nproc)
                printf("  warning: other processes kept %.2f of the %ld cores busy during the "
                       "%d-thread runs: the %d-thread figures are low; rerun on a quiet machine\n",
                       busy, nproc, o.threads[ti], o.threads[ti]);
        }
        for (int ti = 0; ti < o.nthreads; ti++)
            printf("  particle-steps/s/core at %d thread(s): %.4g   target >= %.3g  %s\n",
                   o.threads[ti], med_ps[ti], TARGET_PSTEPS,
                   verdict(med_ps[ti] >= TARGET_PSTEPS));
        if (one >= 0)
            for (int ti = 0; ti < o.nthreads; ti++) {
                if (ti == one)
                    continue;
                double sp = med_wall[one] / med_wall[ti];
                printf("  speed-up %d threads over 1: %.3f", o.threads[ti], sp);
                if (ti == two)
                    printf("   target >= %.2g  %s", TARGET_SPEEDUP, verdict(sp >= TARGET_SPEEDUP));
                if ((long)o.threads[ti] > nproc)
                    printf("   (oversubscribed: %ld cores)", nproc);
                printf("\n");
            }
        /* Roofline: the passes' flop rates per core against the core's peak and bandwidth;
         * the intensity is the pass's flops over the resident state (bytes_per_particle). */
        const double ai_d = fl_dens * dens / ((double)N * (double)bytes[cidx]);
        const double ai_f = fl_force * forc / ((double)N * (double)bytes[cidx]);
        for (int ti = 0; ti < o.nthreads; ti++) {
            const double gd = med_dr[ti] * fl_dens * 1e-9, gf = med_fr[ti] * fl_force * 1e-9;
            printf("  roofline at %d thread(s): force %.3g GFLOP/s/core (%.1f %% of peak, %.1f %% "
                   "of the library-flags peak, %.0f cycles a pair)",
                   o.threads[ti], gf, 100.0 * gf / peak, 100.0 * gf / peak_base,
                   clock_ghz * 1e9 / med_fr[ti]);
            if (fl_dens)
                printf(", density %.3g GFLOP/s/core (%.1f %% of peak, %.0f cycles a pair)", gd,
                       100.0 * gd / peak, clock_ghz * 1e9 / med_dr[ti]);
            printf("\n");
        }
        printf("  intensity: force %.2f, density %.2f flops per resident byte; the bandwidth "
               "roof there: %.3g and %.3g GFLOP/s\n",
               ai_f, ai_d, ai_f * triad, ai_d * triad);
        printf("  final state bit-identical across all %d runs: %s\n\n", o.nthreads * R,
               hash_ok ? "yes" : "NO (determinism broken)");
        if (!hash_ok)
            all_ok = 0;

        for (int ti = 0; ti < o.nthreads; ti++)
            for (int r = 0; r < R; r++) {
                const run_result *rr = &res[ti * R + r];
                const int T = o.threads[ti];
                fprintf(csv, "%s,%d,%d,1,%zu,%ld,%ld,%.9g,%.6f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g",
                        cfg->name, T, r, N, o.steps, o.warmup, spacing, rr->wall,
                        (double)N * (double)o.steps / rr->wall / T, ppp, dens * rps, forc * rps,
                        dens * rps * (double)o.steps / rr->stage[SIM_T_DENSITY] / T,
                        forc * rps * (double)o.steps / rr->stage[SIM_T_FORCES] / T);
                for (int k = 0; k < SIM_T_COUNT; k++)
                    fprintf(csv, ",%.6f", rr->stage[k]);
                fprintf(csv, ",%.6f,%.4f,%zu,", rr->other, rr->foreign, bytes[cidx]);
                if (one >= 0)
                    fprintf(csv, "%.6g", med_wall[one] / med_wall[ti]);
                fprintf(csv, ",%d,", rr->hash == ref);
                csv_text(csv, model);
                fprintf(csv, ",%ld", nproc);
                const double dr_r = dens * rps * (double)o.steps / rr->stage[SIM_T_DENSITY] / T;
                const double fr_r = forc * rps * (double)o.steps / rr->stage[SIM_T_FORCES] / T;
                const double gd = fl_dens * dr_r * 1e-9, gf = fl_force * fr_r * 1e-9;
                fprintf(csv, ",%s,%d,%.4f,%.4f,%.4f,%.4f,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                             "%.6g,%.1f,%.4f,%.6g",
                        scheme, dim, clock_ghz, ghz_info, peak, triad, fl_dens, fl_force,
                        fl_dens ? gd : 0.0, gf, fl_dens ? gd / peak : 0.0, gf / peak,
                        fl_dens ? clock_ghz * 1e9 / dr_r : 0.0, clock_ghz * 1e9 / fr_r, ai_d,
                        ai_f, rr->heap_pp, peak_base, gf / peak_base);
                /* Amdahl from CPU time: thread 0 = s + p / T, each other thread p / T */
                fprintf(csv, ",%.6f,%.6g,%.6f,", rr->cpu, (double)N * (double)o.steps / rr->cpu,
                        rr->cpu_t0);
                if (T > 1) {
                    const double sp = rr->cpu_t0 - rr->cpu_rest, pp = T * rr->cpu_rest;
                    fprintf(csv, "%.6f,%.6g", rr->cpu_rest, sp / (sp + pp));
                } else
                    fputc(',', csv);
                fprintf(csv, ",%.4f\n", clock_team[ti]);
            }
        free(res);
    }
    /* The models that were not timed still report their footprint. */
    for (int c = 0; c < MAX_CONFIGS; c++) {
        int timed = 0;
        for (int ci = 0; ci < o.ntimed; ci++)
            timed |= o.timed[ci] == &CONFIGS[c];
        if (timed)
            continue;
        fprintf(csv, "%s,,,1,%zu,,,%.9g,,,,,,,", CONFIGS[c].name, N, spacing);
        for (int k = 0; k < SIM_T_COUNT; k++)
            fputc(',', csv);
        fprintf(csv, ",,,%zu,,,", bytes[c]);
        csv_text(csv, model);
        fprintf(csv, ",%ld,%s,%d,%.4f,%.4f,%.4f,%.4f,,,,,,,,,,,,%.4f,,,,,,,\n", nproc, scheme, dim,
                clock_ghz, ghz_info, peak, triad, peak_base);
    }
    fclose(csv);
    printf("csv: %s\n", o.csv);
    if (failed) {
        printf("run failed (see the message above); figures incomplete\n");
        return 1;
    }
    return all_ok ? 0 : 1;
}
