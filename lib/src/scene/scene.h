/* scene: the scene description (YAML, SI units) parsed into a plain struct, with
 * defaults, validation, dotted-key overrides and a resolved dump.
 *
 * Invariants:
 * - Every key lives in one table (scene/keys.c) with its type, default, unit, range and doc;
 *   parsing, --set overrides, the resolved dump and the README table all come from it.
 * - Unknown keys, wrong types, out-of-range values, missing required keys and malformed
 *   YAML are SPH_ERR_INPUT with a message "FILE:LINE: key 'a.b.c': what is wrong".
 * - Parsing never touches the file system beyond reading the scene file. */
#ifndef SPH_SCENE_H
#define SPH_SCENE_H

#include "base/common.h"
#include "physics/kernels.h"

#ifdef __cplusplus
extern "C" {
#endif


typedef enum scene_integrator {
    INTEG_EULER = 0,  /* "euler": semi-implicit (4.16-4.17) */
    INTEG_MODEULER,   /* "modified-euler": Heun predictor-corrector */
    INTEG_MIDPOINT,   /* "midpoint" */
    INTEG_RK4,        /* "rk4" */
    INTEG_LEAPFROG,   /* "leapfrog" (4.18-4.20) */
    INTEG_BOUNDED,    /* "energy-bounded": two-step Euler with per-particle alpha (3.4) */
    INTEG_COUNT
} scene_integrator;

typedef enum scene_scheme {
    SCHEME_GRAPHICS = 0, /* "graphics": the seed's p = k (rho - rho_0), Müller forces (4.6) */
    SCHEME_WCSPH,        /* "wcsph": Tait EOS, symmetric pressure gradient, Monaghan viscosity */
    SCHEME_COUNT
} scene_scheme;

typedef enum scene_density {
    DENSITY_CONTINUITY = 0, /* "continuity": d rho/dt = sum m_j v_ij . grad W (+ delta-SPH) */
    DENSITY_SUMMATION,      /* "summation": rho = sum m_j W (2.15) */
    DENSITY_COUNT
} scene_density;

typedef enum scene_wall_particles {
    WALLP_NONE = 0, /* "none": geometric collisions only */
    WALLP_DYNAMIC,  /* "dynamic": fixed particles with the fluid's density equation (Crespo 2007) */
    WALLP_ADAMI,    /* "adami": pressure extrapolated from the fluid (Adami, Hu & Adams 2012) */
    WALLP_COUNT
} scene_wall_particles;

enum { SCENE_INITIAL_NONE = 0, SCENE_INITIAL_TAYLOR_GREEN = 1 }; /* fluid.initial_velocity */

#define SCENE_MAX_ITEMS 32
#define SCENE_MAX_FIELDS 16

typedef struct scene_box {
    double lo[3], hi[3]; /* m; the third component is ignored in 2D */
} scene_box;

typedef struct scene_plane { /* a wall: the fluid side is where (x - point) . normal >= 0 */
    double point[3];         /* m */
    double normal[3];        /* unit after validation (normalised by the parser) */
    double restitution;      /* lambda in [0, 1] */
} scene_plane;

typedef struct scene_block { /* a box filled on a lattice */
    scene_box box;
    double spacing;     /* m; 0 = fluid.spacing */
    double velocity[3]; /* m/s initial velocity */
} scene_block;

typedef struct scene_emitter { /* adds particles on a lattice in `box` at `rate` */
    scene_box box;
    double spacing;     /* m; 0 = fluid.spacing */
    double velocity[3]; /* m/s of new particles */
    double rate;        /* particles/s */
    double start, stop; /* s; stop < 0 = never */
} scene_emitter;

typedef struct scene_force { /* a scheduled body acceleration, added to gravity */
    double accel[3];         /* m/s^2 */
    double start, stop;      /* s; active for start <= t < stop */
} scene_force;

typedef struct scene {
    /* identity */
    char name[128];  /* scene.name: output file stem; [A-Za-z0-9_-] only */
    char file[512];  /* path given (or "<built-in>") for messages */
    char *text;      /* the scene's full YAML text (owned) */

    int dim; /* 2 or 3 */

    /* domain: the neighbour grid covers it; particles outside are errors (lost) */
    scene_box domain;
    int box_walls;              /* walls.box: put-back walls on all faces of the domain */
    int box_open_top;           /* walls.open_top: no wall on the face opposite gravity */
    double box_restitution;     /* walls.restitution, lambda for the box walls */
    int nplanes;
    scene_plane planes[SCENE_MAX_ITEMS];

    /* fluid */
    double spacing;      /* fluid.spacing: lattice spacing, m (required) */
    double rest_density; /* fluid.rest_density rho_0, kg/m^3 (EOS); may be 0 (seed) */
    double stiffness;    /* fluid.stiffness k, m^2/s^2 (p = k (rho - rho_0), Pa) */
    double viscosity;    /* fluid.viscosity mu, Pa s */
    double mass;         /* fluid.mass, kg per particle; 0 = mass_density * spacing^dim */
    double mass_density; /* fluid.mass_density, kg/m^3 used only to derive mass */
    double h;            /* kernel.h, smoothing length m; 0 = h_factor * spacing */
    double h_factor;     /* kernel.h_factor */
    kernel_kind k_density, k_pressure, k_viscosity, k_colour; /* kernel.density ... */
    double jitter;       /* fluid.jitter: lattice jitter as a fraction of spacing, [0, 0.5) */
    unsigned long seed;  /* fluid.seed for the jitter rng */
    int nblocks;
    scene_block blocks[SCENE_MAX_ITEMS];
    int nemitters;
    scene_emitter emitters[SCENE_MAX_ITEMS];

    /* physics switches */
    int use_viscosity;       /* physics.viscosity */
    int use_xsph;            /* physics.xsph */
    double xsph_eps;         /* physics.xsph_eps in [0, 1] */
    int use_internal_energy; /* physics.internal_energy */
    int use_surface;         /* physics.surface: colour field, normal, surface flag */
    double surface_threshold; /* physics.surface_threshold, 1/m: |n| above -> surface */

    double gravity[3]; /* m/s^2 */
    int nforces;
    scene_force forces[SCENE_MAX_ITEMS];

    /* energy reference: heights are (x - floor_point) . (-gravity/|g|) */
    double floor_point[3]; /* energy.floor_point; default: domain lower corner */

    /* integrator */
    scene_integrator integrator; /* integrator.name */
    double dt;                   /* integrator.dt, s (fixed, or the maximum with cfl) */
    int adaptive;                /* integrator.adaptive: CFL dt */
    double cfl;                  /* integrator.cfl */
    int hand_on;                 /* integrator.hand_on: energy-bounded surplus hand-on */
    double alpha_clamp_tol;      /* not a key: alpha below 1 - this counts as clamped */

    /* run and output */
    double t_end;           /* run.end_time, s */
    long max_steps;         /* run.max_steps; 0 = no limit */
    double max_wall_time;   /* run.max_wall_time, wall-clock s; 0 = none */
    double output_interval; /* output.interval, s; 0 = only the final snapshot */
    double checkpoint_interval; /* output.checkpoint_interval, wall-clock s; 0 = none */
    int keep_checkpoints;       /* output.keep_checkpoints */
    int nfields;            /* output.fields: optional names, 0 = all available */
    char fields[SCENE_MAX_FIELDS][32];

    /* scheme.* */
    scene_scheme scheme;     /* scheme.name */
    kernel_kind k_scheme;   /* scheme.kernel: every sum of the wcsph scheme */
    double sound_speed;      /* scheme.sound_speed c_0, m/s; derived when 0 */
    double eos_gamma;        /* scheme.eos_exponent */
    double av_alpha;         /* scheme.artificial_viscosity */
    scene_density density;   /* scheme.density */
    double delta;            /* scheme.delta (delta-SPH) */
    int hydrostatic_start;   /* scheme.hydrostatic_start */

    /* boundary.* */
    scene_wall_particles wall_particles; /* boundary.particles */
    int wall_layers;                     /* boundary.layers; 0 = derived from the support */
    int nobstacles;
    scene_box obstacles[SCENE_MAX_ITEMS]; /* boundary.obstacles: solid boxes of wall particles */

    int clamp_pressure; /* fluid.clamp_negative_pressure: p = max(0, k (rho - rho_0)) */

    /* failure detection (checks.*) */
    double check_energy_factor; /* 0 = off */
    double check_density_min, check_density_max; /* kg/m^3, 0 = off; wcsph: derived */
    int check_domain;
    double check_speed_factor; /* checks.speed_factor: |v| above this x expected_speed; 0 = off */
    double check_step_distance; /* checks.step_distance: |v| dt above this x h stops; 0 = off */
    double expected_speed;     /* not a key: the scene's expected top speed, m/s (derived) */

    /* decomposition.* (MPI) */
    int slab_axis;        /* 0 = auto (longest), 1 = x, 2 = y, 3 = z */
    long balance_interval; /* steps; 0 = only at the start */

    /* periodic boundaries and the analytic initial velocity (domain.periodic, fluid.initial_*), and the laminar viscosity their validation needs */
    char periodic_axes[SCENE_MAX_FIELDS][32]; /* domain.periodic: axis names */
    int nperiodic;
    int periodic[3];          /* not a key: 1 on a periodic axis (derived by finalize) */
    int initial_velocity;     /* fluid.initial_velocity: SCENE_INITIAL_* */
    double initial_amplitude; /* fluid.initial_amplitude U, m/s */
    double laminar_nu;        /* scheme.laminar_viscosity: Morris' viscosity nu, m^2/s */

    void *priv; /* parser-private: per-key provenance for scene_dump (owned) */
} scene;

/* Parse YAML text. `file` names the source in messages. On error returns SPH_ERR_INPUT with
 * err->msg "FILE:LINE: key 'path': ...". The scene keeps a copy of the text. */
sph_status scene_parse(scene *s, const char *text, const char *file, sph_error *err);
/* Read and parse a file (message names the file if it cannot be read). */
sph_status scene_load_file(scene *s, const char *path, sph_error *err);
/* The built-in default scene text (3D dam break). */
const char *scene_default_text(void);
/* Apply one override by dotted path, e.g. "integrator.dt" = "0.002"; list items as
 * "fluid.blocks.0.lo". Validated as in the file; the error names "--set KEY". */
sph_status scene_set(scene *s, const char *key, const char *value, sph_error *err);
/* Cross-key validation after overrides (blocks inside the domain, etc.) and derived values
 * (h, mass). Must be called before use; idempotent. */
sph_status scene_finalize(scene *s, sph_error *err);
/* Resolved scene as YAML text with "# file" / "# default" / "# set" comments (malloc'ed). */
char *scene_dump(const scene *s);
/* A failed check across keys, named where top-level key `path` was set: "FILE:LINE: key
 * 'path': ..." (line 1 for a default) or "--set path: ..." (for the schemes' own checks). */
sph_status scene_fail_key(const scene *s, const char *path, sph_error *err, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 4, 5)))
#endif
    ;
void scene_free(scene *s);
/* The key that sets h: "kernel.h" when given, else "fluid.spacing" (h = h_factor x it). */
const char *scene_h_key(const scene *s);

/* Limits that keep every value validation accepts affordable (scene/check.c, model.c, read.c
 * check them; README.md lists them). */
#define SCENE_MAX_H_RATIO 8          /* h / fluid.spacing */
#define SCENE_MAX_TEXT_BYTES (1u << 20) /* a scene's YAML text */
#define SCENE_MAX_DEPTH 16           /* nesting of YAML mappings and sequences */
/* The markdown table of every key (drivers/scenes/README.md holds it between
 * <!-- keys:begin --> and <!-- keys:end -->; a test keeps the two equal). malloc'ed. */
char *scene_keys_markdown(void);

/* Names used in the YAML for enums (for messages and dumps). */
const char *scene_kernel_name(kernel_kind k);
const char *scene_integrator_name(scene_integrator i);
const char *scene_scheme_name(scene_scheme s);

#ifdef __cplusplus
}
#endif
#endif
