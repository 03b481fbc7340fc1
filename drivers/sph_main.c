/* sph: the command-line driver over libsph's public API.
 *
 *   sph run [SCENE.yaml] [--out DIR] [--set KEY=VALUE ...] [--steps N]
 *           [--snapshot-every N] [--restart FILE.h5 | latest] [--overwrite] [--quiet]
 *           [--max-wall-time T] [--checkpoint-every T] [--keep-checkpoints K]
 *   sph check SCENE.yaml [--set KEY=VALUE ...] [--build] [--ranks N[:K]]
 *   sph info FILE.h5 [--verify]
 *   sph --help | --version
 *
 * Exit codes: 0 success, 1 runtime failure (blow-up, I/O), 2 bad input or usage, 3 stopped
 * early and resumable (a signal, the stop file, the wall-time limit).
 * Progress goes to stderr: a live line on a terminal, a plain line every 5 s otherwise.
 *
 * Invariants: the driver owns the process: it installs the signal handlers (they only hand
 * the signal to sph_request_stop) and chooses the exit code; the library decides when, at
 * the same step on every rank, and writes the snapshot. */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include <limits.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sph/sph.h"

#define MAX_SETS 256

static const char *usage_text =
    "usage:\n"
    "  sph run [SCENE.yaml] [--out DIR] [--set KEY=VALUE ...] [--steps N]\n"
    "          [--snapshot-every N] [--restart FILE.h5 | latest] [--overwrite] [--quiet]\n"
    "          [--timings] [--max-wall-time T] [--checkpoint-every T] [--keep-checkpoints K]\n"
    "      Run a scene (the built-in 3D dam break without SCENE). Writes DIR/<name>.xdmf,\n"
    "      DIR/<name>_<step>.h5, DIR/<name>_energy.csv and DIR/<name>_used.yaml.\n"
    "      --set overrides any scene key by its dotted path (integrator.dt=0.002).\n"
    "      --steps N runs N steps from the start (or from the restart snapshot's step).\n"
    "      --snapshot-every N writes a snapshot every N steps instead of output.interval.\n"
    "      --restart continues from a snapshot (with its own scene unless SCENE is given);\n"
    "        --restart latest from the newest one in DIR that passes the restart check.\n"
    "      --overwrite: a fresh run into a DIR holding a run of the same scene replaces it\n"
    "        (without it the run exits 2 naming the files).\n"
    "      --max-wall-time T (seconds or HH:MM:SS) stops before T with a snapshot (exit 3).\n"
    "      --checkpoint-every T writes a checkpoint every T wall-clock seconds, keeping the\n"
    "        newest K (--keep-checkpoints K, default 2); scheduled snapshots always stay.\n"
    "      SIGTERM, SIGINT, SIGUSR1 or a file DIR/stop: finish the step, write a snapshot,\n"
    "        exit 3; a second SIGTERM or SIGINT ends the process at once.\n"
    "      --timings prints the seconds spent per stage (rank 0's) when the run ends.\n"
    "  sph check SCENE.yaml [--set KEY=VALUE ...] [--build] [--ranks N[:K]]\n"
    "      Validate a scene and print every resolved key and where its value came from.\n"
    "      --build also makes the particles and checks the start state as run does (the\n"
    "      rates at t = 0, the failure checks), writing nothing, and prints their count.\n"
    "      --ranks N:K checks the memory and the slabs for a run on N ranks, K on a node\n"
    "        (default 1), against this machine's memory as one node's.\n"
    "  sph info FILE.h5 [--verify]\n"
    "      Print a snapshot's header. --verify also reads every dataset and checks its\n"
    "      checksum and the ranges a restart needs (exit 2 naming what is wrong).\n"
    "  sph --help | --version\n"
    "exit codes: 0 ok, 1 runtime failure, 2 bad input or usage, 3 stopped early (resumable:\n"
    "  continue with sph run --restart latest --out DIR)\n";

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int usage_error(const char *msg, const char *arg)
{
    fprintf(stderr, "sph: %s%s%s\n%s", msg, arg ? ": " : "", arg ? arg : "", usage_text);
    return 2;
}

static int is_root = 1; /* rank 0 (or no MPI) prints progress and results */

static int fail(sph_sim *sim, sph_status st)
{
    if (sph_sim_is_root(sim))
        fprintf(stderr, "sph: error: %s\n", sph_sim_error(sim));
    sph_sim_destroy(sim);
    return st == SPH_ERR_INPUT ? 2 : 1;
}

static int parse_long(const char *s, long *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < 0)
        return 0;
    *out = v;
    return 1;
}

/* N or N:K (the ranks, the ranks a node holds; K is 1 when not given), positive ints. */
static int parse_ranks(const char *s, long *n, long *k)
{
    char buf[32];
    const size_t len = strlen(s);
    if (len >= sizeof buf)
        return 0;
    memcpy(buf, s, len + 1);
    char *colon = strchr(buf, ':');
    if (colon)
        *colon = '\0';
    *k = 1;
    return parse_long(buf, n) && *n > 0 && *n <= INT_MAX &&
           (!colon || (parse_long(colon + 1, k) && *k > 0 && *k <= INT_MAX));
}

/* Seconds, or [[HH:]MM:]SS (Slurm's --time style); fractions allowed in the seconds. */
static int parse_duration(const char *s, double *out)
{
    double parts[3];
    int n = 0;
    const char *p = s;
    while (n < 3) {
        char *end;
        if (!*p || *p == '-' || *p == '+')
            return 0;
        parts[n++] = strtod(p, &end);
        if (end == p || parts[n - 1] < 0)
            return 0;
        if (*end == '\0')
            break;
        if (*end != ':')
            return 0;
        p = end + 1;
    }
    if (*p && strchr(p, ':'))
        return 0;
    double t = 0;
    for (int i = 0; i < n; i++)
        t = 60.0 * t + parts[i];
    *out = t;
    return 1;
}

typedef struct cli {
    const char *scene, *out, *restart;
    const char *sets[MAX_SETS];
    int nsets;
    long steps, snap_every, keep_ckpt;
    double max_wall, ckpt_every; /* < 0: not given */
    int quiet, timings, overwrite, latest, build;
    long plan_ranks, plan_node_ranks; /* check --ranks N[:K]; 0: not given */
} cli;

static int parse_cli(int argc, char **argv, int first, cli *c, int allow_run_opts)
{
    memset(c, 0, sizeof *c);
    c->max_wall = c->ckpt_every = -1;
    for (int i = first; i < argc; i++) {
        const char *a = argv[i];
        int has_next = i + 1 < argc;
        /* The options that take a positive count. */
        long *count = !allow_run_opts                          ? NULL
                      : strcmp(a, "--steps") == 0            ? &c->steps
                      : strcmp(a, "--snapshot-every") == 0   ? &c->snap_every
                      : strcmp(a, "--keep-checkpoints") == 0 ? &c->keep_ckpt
                                                             : NULL;
        if (count) {
            if (!has_next || !parse_long(argv[i + 1], count) || *count == 0) {
                char msg[64];
                snprintf(msg, sizeof msg, "%s needs a positive integer", a);
                return usage_error(msg, has_next ? argv[i + 1] : NULL);
            }
            i++;
            continue;
        }
        if (strcmp(a, "--set") == 0) {
            if (!has_next)
                return usage_error("--set needs KEY=VALUE", NULL);
            if (c->nsets >= MAX_SETS)
                return usage_error("too many --set options (limit 256)", NULL);
            if (!strchr(argv[i + 1], '='))
                return usage_error("--set needs KEY=VALUE", argv[i + 1]);
            c->sets[c->nsets++] = argv[++i];
        } else if (allow_run_opts && strcmp(a, "--out") == 0) {
            if (!has_next)
                return usage_error("--out needs a directory", NULL);
            c->out = argv[++i];
        } else if (allow_run_opts && strcmp(a, "--restart") == 0) {
            if (!has_next)
                return usage_error("--restart needs a snapshot file", NULL);
            c->restart = argv[++i];
        } else if (allow_run_opts && (strcmp(a, "--max-wall-time") == 0 ||
                                      strcmp(a, "--checkpoint-every") == 0)) {
            double *v = a[2] == 'm' ? &c->max_wall : &c->ckpt_every;
            if (!has_next || !parse_duration(argv[i + 1], v))
                return usage_error(a[2] == 'm' ? "--max-wall-time needs seconds or HH:MM:SS"
                                               : "--checkpoint-every needs seconds or HH:MM:SS",
                                   has_next ? argv[i + 1] : NULL);
            i++;
        } else if (!allow_run_opts && strcmp(a, "--build") == 0) {
            c->build = 1;
        } else if (!allow_run_opts && strcmp(a, "--ranks") == 0) {
            if (!has_next || !parse_ranks(argv[i + 1], &c->plan_ranks, &c->plan_node_ranks))
                return usage_error("--ranks needs N or N:K, positive integers (the ranks, the "
                                   "ranks a node holds)",
                                   has_next ? argv[i + 1] : NULL);
            i++;
        } else if (allow_run_opts && strcmp(a, "--overwrite") == 0) {
            c->overwrite = 1;
        } else if (allow_run_opts && strcmp(a, "--quiet") == 0) {
            c->quiet = 1;
        } else if (allow_run_opts && strcmp(a, "--timings") == 0) {
            c->timings = 1;
        } else if (a[0] == '-' && a[1] == '-') {
            return usage_error("unknown option", a);
        } else if (!c->scene) {
            c->scene = a;
        } else {
            return usage_error("more than one scene file given", a);
        }
    }
    if (c->build && c->plan_ranks > 1)
        return usage_error("--build makes the whole run's particles in this process; use "
                           "--ranks without it", NULL);
    c->latest = c->restart && strcmp(c->restart, "latest") == 0;
    if (c->latest && c->overwrite)
        return usage_error("--overwrite would remove the run --restart latest continues", NULL);
    return 0;
}

/* Loads the scene (file, snapshot's own, or built-in) and applies --set overrides. */
static sph_status load_scene(sph_sim *sim, const cli *c)
{
    sph_status st;
    if (c->scene)
        st = sph_sim_load_scene_file(sim, c->scene);
    else if (c->restart)
        st = sph_sim_load_scene_from_snapshot(sim, c->restart);
    else
        st = sph_sim_load_default_scene(sim);
    for (int i = 0; st == SPH_OK && i < c->nsets; i++) {
        char key[512];
        const char *eq = strchr(c->sets[i], '=');
        size_t kl = (size_t)(eq - c->sets[i]);
        if (kl >= sizeof key)
            kl = sizeof key - 1;
        memcpy(key, c->sets[i], kl);
        key[kl] = '\0';
        st = sph_sim_set(sim, key, eq + 1);
    }
    /* The batch options are scene keys (one table, stored in snapshots, so a resubmitted
     * restart keeps them); the option wins over the scene's value. */
    char v[64];
    if (st == SPH_OK && c->max_wall >= 0) {
        snprintf(v, sizeof v, "%.17g", c->max_wall);
        st = sph_sim_set(sim, "run.max_wall_time", v);
    }
    if (st == SPH_OK && c->ckpt_every >= 0) {
        snprintf(v, sizeof v, "%.17g", c->ckpt_every);
        st = sph_sim_set(sim, "output.checkpoint_interval", v);
    }
    if (st == SPH_OK && c->keep_ckpt > 0) {
        snprintf(v, sizeof v, "%ld", c->keep_ckpt);
        st = sph_sim_set(sim, "output.keep_checkpoints", v);
    }
    return st;
}

/* Stop signals received so far. */
static volatile sig_atomic_t stop_signals;

/* Async-signal-safe: a store, and for a second SIGINT or SIGTERM the default action (what
 * is on disk is whole: every file is written under a temporary name and renamed). A
 * repeated SIGUSR1 (a batch system's warning) is only the same request again. */
static void on_stop_signal(int sig)
{
    if (stop_signals > 0 && sig != SIGUSR1) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    stop_signals = stop_signals + 1;
    sph_request_stop(sig);
}

/* After MPI started (its runtime may install handlers of its own; ours come last). */
static void install_stop_handlers(void)
{
    static const int sigs[] = {SIGTERM, SIGINT, SIGUSR1};
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < 3; i++)
        sigaddset(&sa.sa_mask, sigs[i]); /* one handler at a time */
    for (int i = 0; i < 3; i++)
        sigaction(sigs[i], &sa, NULL);
}

/* Threads crowded onto fewer CPUs than they are: Open MPI binds a rank to one core unless
 * told otherwise, and the run then takes T times as long without a word. */
static void warn_affinity(void)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    const int threads = sph_max_threads();
    if (sched_getaffinity(0, sizeof set, &set) != 0 || CPU_COUNT(&set) >= threads)
        return;
    fprintf(stderr, "sph: warning: %d OpenMP threads but this process may run on %d CPU%s only "
            "(its affinity mask); under mpiexec give --bind-to none, or reserve cores with "
            "--map-by ppr:1:node:pe=%d\n",
            threads, CPU_COUNT(&set), CPU_COUNT(&set) == 1 ? "" : "s", threads);
}

static const char *signal_name(int sig)
{
    return sig == SIGTERM ? "SIGTERM" : sig == SIGINT ? "SIGINT" : sig == SIGUSR1 ? "SIGUSR1"
                                                                                 : NULL;
}

/* The one line of a stopped run: why, where, and the command that continues it. */
static void print_stop(sph_sim *sim, const cli *c)
{
    char why[1200];
    const char *dir = c->out && *c->out ? c->out : ".";
    switch (sph_sim_stop_reason(sim)) {
    case SPH_STOP_SIGNAL: {
        const char *n = signal_name(sph_sim_stop_signal(sim));
        if (n)
            snprintf(why, sizeof why, "on %s", n);
        else
            snprintf(why, sizeof why, "on signal %d", sph_sim_stop_signal(sim));
        break;
    }
    case SPH_STOP_FILE:
        snprintf(why, sizeof why, "on the stop file %s/stop (removed)", dir);
        break;
    case SPH_STOP_WALL_TIME:
        snprintf(why, sizeof why, "before the wall-time limit of %.6g s (%.3g s elapsed)",
                 sph_sim_wall_limit(sim), sph_sim_wall_elapsed(sim));
        break;
    default:
        snprintf(why, sizeof why, "on request");
    }
    char launcher[64] = "";
    if (sph_sim_ranks(sim) > 1)
        snprintf(launcher, sizeof launcher, "mpiexec -n %d ", sph_sim_ranks(sim));
    fprintf(stderr, "sph: stopped at step %ld (t = %.6g s) %s; snapshot %s; continue with: "
            "%ssph run --restart latest%s%s\n",
            sph_sim_step_index(sim), sph_sim_time(sim), why, sph_sim_last_snapshot(sim),
            launcher, c->out ? " --out " : "", c->out ? c->out : "");
    fflush(stderr);
}

/* --restart latest: the newest snapshot that passes the restart check, into buf. */
static sph_status find_latest(sph_sim *sim, cli *c, char *buf, size_t cap)
{
    char skipped[4096];
    sph_status st = sph_sim_find_latest_snapshot(sim, c->out ? c->out : "", buf, cap, skipped,
                                                 sizeof skipped);
    if (sph_sim_is_root(sim) && skipped[0]) {
        /* one warning line per skipped file, as the library wrote them */
        for (char *line = strtok(skipped, "\n"); line; line = strtok(NULL, "\n"))
            fprintf(stderr, "sph: warning: %s\n", line);
    }
    if (st == SPH_OK)
        c->restart = buf;
    return st;
}

static void progress(sph_sim *sim, const cli *c, double t_start, long step0, int tty, int final)
{
    sph_energy e;
    sph_sim_energy(sim, &e);
    double el = now_s() - t_start;
    long done = sph_sim_step_index(sim) - step0;
    double rate = el > 0 ? (double)done / el : 0.0;
    double eta = 0.0;
    if (c->steps > 0 && rate > 0)
        eta = (double)(c->steps - done) / rate;
    else if (el > 0 && sph_sim_time(sim) > 0) {
        double simrate = sph_sim_time(sim) / el; /* rough: from the restart point it is biased */
        eta = simrate > 0 ? (sph_sim_end_time(sim) - sph_sim_time(sim)) / simrate : 0.0;
    }
    if (eta < 0)
        eta = 0;
    fprintf(stderr, "%sstep %ld  t = %.4f s  %.1f steps/s  ETA %.0f s  E = %.6g J  N = %zu%s",
            tty ? "\r" : "", sph_sim_step_index(sim), sph_sim_time(sim), rate, eta, e.total,
            sph_sim_particle_count(sim), tty ? (final ? "\n" : "   ") : "\n");
    fflush(stderr);
}

static int cmd_run(int argc, char **argv)
{
    cli c;
    int rc = parse_cli(argc, argv, 2, &c, 1);
    if (rc)
        return rc;
    sph_sim *sim;
    if (sph_sim_create(&sim) != SPH_OK) {
        fprintf(stderr, "sph: out of memory\n");
        return 1;
    }
    install_stop_handlers();
    char latest[2048];
    sph_status st = SPH_OK;
    /* Without a scene file the snapshot names the scene; with one, its name picks the files. */
    if (c.latest && !c.scene && (st = find_latest(sim, &c, latest, sizeof latest)) != SPH_OK)
        return fail(sim, st);
    st = load_scene(sim, &c);
    if (st == SPH_OK && c.latest && c.scene)
        st = find_latest(sim, &c, latest, sizeof latest);
    if (st != SPH_OK)
        return fail(sim, st);
    const char *yaml;
    if ((st = sph_sim_resolved_scene(sim, &yaml)) != SPH_OK)
        return fail(sim, st);
    sph_run_options opt;
    memset(&opt, 0, sizeof opt);
    opt.out_dir = c.out ? c.out : "";
    opt.steps = c.steps;
    opt.snapshot_every = c.snap_every;
    opt.write_outputs = 1;
    opt.overwrite = c.overwrite;
    if ((st = sph_sim_init(sim, &opt, c.restart)) != SPH_OK)
        return fail(sim, st);
    is_root = sph_sim_is_root(sim);
    if (is_root)
        warn_affinity();
    if (is_root && sph_sim_warnings(sim)[0])
        fprintf(stderr, "sph: warning: %s\n", sph_sim_warnings(sim));
    if (!is_root)
        c.quiet = 1;
    int tty = isatty(2);
    double t0 = now_s(), last = t0;
    long step0 = sph_sim_step_index(sim);
    while (!sph_sim_done(sim)) {
        if ((st = sph_sim_step(sim)) != SPH_OK)
            return fail(sim, st);
        double t = now_s();
        if (!c.quiet && (t - last >= (tty ? 0.5 : 5.0))) {
            progress(sim, &c, t0, step0, tty, 0);
            last = t;
        }
    }
    double t_loop = now_s() - t0; /* the step loop, without the final snapshot */
    if ((st = sph_sim_finish(sim)) != SPH_OK)
        return fail(sim, st);
    if (!c.quiet)
        progress(sim, &c, t0, step0, tty, 1);
    if (sph_sim_stop_reason(sim) != SPH_STOP_NONE) {
        if (is_root)
            print_stop(sim, &c);
        sph_sim_destroy(sim);
        return 3;
    }
    if (is_root && c.timings) {
        double sec[16];
        const char *names[16];
        int ns = sph_sim_stage_times(sim, sec, names, 16);
        /* one write, so the other ranks' traffic lines cannot cut it */
        char line[1024];
        int len = snprintf(line, sizeof line, "timings: ranks %d steps %ld particles %zu wall %.6f",
                           sph_sim_ranks(sim), sph_sim_step_index(sim) - step0,
                           sph_sim_particle_count(sim), t_loop);
        for (int i = 0; i < ns && i < 16 && len > 0 && (size_t)len < sizeof line; i++)
            len += snprintf(line + len, sizeof line - (size_t)len, " %s %.6f", names[i], sec[i]);
        if (len > 0 && (size_t)len < sizeof line - 1) {
            line[len] = '\n';
            fwrite(line, 1, (size_t)len + 1, stderr);
        }
    }
    if (c.timings && sph_sim_ranks(sim) > 1) {
        /* every rank's halo and migration volumes, one whole line each (one write, so lines
         * of different ranks do not interleave) */
        int64_t v[32];
        const char *names[32];
        int nv = sph_sim_comm_traffic(sim, v, names, 32);
        char line[1024];
        int len = snprintf(line, sizeof line, "traffic: rank %d ranks %d", sph_sim_rank(sim),
                           sph_sim_ranks(sim));
        for (int i = 0; i < nv && i < 32 && len > 0 && (size_t)len < sizeof line; i++)
            len += snprintf(line + len, sizeof line - (size_t)len, " %s %lld", names[i],
                            (long long)v[i]);
        if (len > 0 && (size_t)len < sizeof line - 1) {
            line[len] = '\n';
            fwrite(line, 1, (size_t)len + 1, stderr);
        }
    }
    if (is_root) {
        printf("wrote %s\n", sph_sim_xdmf_path(sim));
        printf("open it in ParaView: paraview %s  (or: File > Open, choose the XDMF reader)\n",
               sph_sim_xdmf_path(sim));
    }
    sph_sim_destroy(sim);
    return 0;
}

static int cmd_check(int argc, char **argv)
{
    cli c;
    int rc = parse_cli(argc, argv, 2, &c, 0);
    if (rc)
        return rc;
    if (!c.scene)
        return usage_error("check needs a scene file", NULL);
    sph_sim *sim;
    if (sph_sim_create(&sim) != SPH_OK)
        return 1;
    sph_status st = load_scene(sim, &c);
    const char *yaml = NULL;
    if (st == SPH_OK && c.plan_ranks > 0)
        st = sph_sim_plan_ranks(sim, (int)c.plan_ranks, (int)c.plan_node_ranks);
    if (st == SPH_OK)
        st = sph_sim_resolved_scene(sim, &yaml);
    if (st != SPH_OK)
        return fail(sim, st);
    fputs(yaml, stdout);
    if (c.build) {
        /* As run starts, with no file written: the particles, the rates at t = 0, the
         * checks of the start state. */
        const sph_run_options o = {NULL, 0, 0, 0, 0};
        if ((st = sph_sim_init(sim, &o, NULL)) != SPH_OK)
            return fail(sim, st);
        fprintf(stderr, "%s: scene '%s' is valid; %zu particles built (%zu bytes each), start "
                "state checked\n", c.scene, sph_sim_scene_name(sim), sph_sim_particle_count(sim),
                sph_sim_bytes_per_particle(sim));
    } else {
        fprintf(stderr, "%s: scene '%s' is valid\n", c.scene, sph_sim_scene_name(sim));
    }
    sph_sim_destroy(sim);
    return 0;
}

static int cmd_info(int argc, char **argv)
{
    const char *file = NULL;
    int verify = 0;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--verify") == 0)
            verify = 1;
        else if (argv[i][0] == '-' && argv[i][1] == '-')
            return usage_error("unknown option", argv[i]);
        else if (file)
            return usage_error("info needs exactly one snapshot file", argv[i]);
        else
            file = argv[i];
    }
    if (!file)
        return usage_error("info needs exactly one snapshot file", NULL);
    char *text = NULL, err[1024];
    sph_status st = sph_snapshot_info(file, &text, err, sizeof err);
    if (st == SPH_OK) {
        fputs(text, stdout);
        free(text);
    }
    /* The header is printed even when the data fail: it says what the file claims. */
    if (st == SPH_OK && verify && (st = sph_snapshot_verify(file, err, sizeof err)) == SPH_OK)
        printf("verified: checksums and ranges OK\n");
    if (st != SPH_OK) {
        fprintf(stderr, "sph: error: %s\n", err);
        return st == SPH_ERR_INPUT ? 2 : 1;
    }
    return 0;
}

static int dispatch(int argc, char **argv)
{
    if (argc < 2)
        return usage_error("no command given", NULL);
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        fputs(usage_text, stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("sph %s\n", sph_version());
        return 0;
    }
    if (strcmp(cmd, "run") == 0)
        return cmd_run(argc, argv);
    if (strcmp(cmd, "check") == 0)
        return cmd_check(argc, argv);
    if (strcmp(cmd, "info") == 0)
        return cmd_info(argc, argv);
    return usage_error("unknown command", cmd);
}

int main(int argc, char **argv)
{
    int rc = dispatch(argc, argv);
    sph_finalize();
    return rc;
}
