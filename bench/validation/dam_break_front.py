#!/usr/bin/python3
"""2D dam break against Martin & Moyce (1952), n^2 = 2: surge front and residual height.

Runs drivers/scenes/dam_break_2d.yaml (a column a = 0.05715 m wide and 2a high; --scene
dam_break_2d_wcsph.yaml for the weakly-compressible scheme with wall particles) at one or
more resolutions, reads the snapshots and compares with the reference tables in refdata:

  front   Z = x_front / a against T = t sqrt(2 g / a)      (Table 2, points with T <= 3)
  height  H = h_back / (2 a) against tau = t sqrt(g / a)   (Table 6, points with tau <= 3)

Definitions (s = the resolution's spacing, R the run's kernel support; particle centres sit
at (i + 1/2) s, so every definition gives 1 on the initial column, the fraction within
0.006 s):
  x_front, three ways (--front picks the one of the target rows; all are written):
    fraction    where phi(x) = sum_j V_j W(|(x, 0) - x_j|) (Wendland C2 of support R,
                V_j = m_j / rho_j, the fluid mirrored in the floor and the back wall) first
                falls below 1/2 going out from the back wall: the leading edge of the
                water on the floor (the default)
    neighbours  max x over floor-layer particles (y < s) with >= 6 fluid neighbours
                within R (brute force over the floor band), + s/2
    max         max x over fluid particles with y < s (the floor layer) + s/2 (the
                definition of the earlier results)
  h_back  = max y over particles with x < s (the layer at the back wall) + s/2
Error: RMS over the reference points of (simulated - measured), the simulated curve linearly
interpolated at the measured times. The observed order is the least-squares slope of
log(front RMS) against log(spacing) (and per pair of successive resolutions). Because the
experiment need not be the limit this model converges to, the RMS change between successive
resolutions (on T, tau in [0, 3]) and the self-convergence order from three resolutions
log(d_coarse / d_fine) / log(ratio) are printed as well.

Every run uses the scene as shipped except: fluid.spacing = a / N, integrator.dt scaled with
the spacing (the scene's 1e-4 at a/40, so the sound CFL number stays 0.35),
run.end_time = tau 3 (0.229 s) plus one interval, output.interval = end / 46.

Writes to --out:
  dam_break_front_curves.csv   N, spacing, t, T, Z (max), tau, H, Z_neighbours, Z_fraction
  dam_break_front_errors.csv   per resolution: particles, steps, wall seconds, RMS errors
  dam_break_front.png          simulated and measured Z(T) (both panels) and H(tau), and
                               the errors against the finest run per definition
  runs/a_N/                    the program's outputs
Prints the metrics last.

Wall particles (dataset /particles/boundary = 1) are left out of both.

--n2 1 runs Martin & Moyce's square column instead (the block's top lowered to a; front
Z = x/a against T = t sqrt(g/a), height H = h/a against tau = t sqrt(g/a), their n^2 = 1
reference files). In general T = n t sqrt(g/a), H = h / (n^2 a).

usage: dam_break_front.py --sph PATH [--scene FILE] [--n2 2|1] [--out DIR]
                          [--resolutions 20,40,80,160 | --spacing [S]]
                          [--threads 2] [--variant NAME] [--set KEY=VALUE ...] [--keep]
                          [--reuse | --curves CSV] [--name STEM]
                          [--front fraction|neighbours|max]

--variant NAME applies a named set of scheme choices (VARIANTS: default, antuono, sun2017,
sun2017-local, antuono+sun2017, antuono+sun2017-local) before any --set. --reuse runs
nothing and reads the snapshots that earlier --keep runs left in OUT/runs/a_N (a run still
going is compared up to its last snapshot); --curves CSV takes the curves from a curves file
an earlier run wrote instead. The self-convergence order against the finest
run (the last resolution): e_k = RMS over T in [0, 3] of Z_k - Z_finest for every coarser
run, the order the least-squares slope of ln e_k against ln spacing. Writes
STEM_summary.csv (case,metric,value,target,pass) with the rows
dam_break_2d,front_self_convergence_order (target >= 1, three resolutions or more) and
dam_break_2d,front_rms_finest (the finest run against the experiment, target <= 0.10),
both for the --front definition (row front_definition), then for every definition D
front_D_self_convergence_order, front_D_error_vs_finest_aN, front_D_rms_finest,
front_D_bias_finest (mean of simulated - measured), front_D_time_shift_T and
front_D_rms_finest_shifted (the shift T0, |T0| <= 0.5, that minimises the RMS when the
simulated curve is moved later by T0, Z_sim(T - T0), and that RMS: information only, the
target rows are unshifted).
"""
import argparse
import csv
import glob
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from summary import write_summary  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "drivers" / "scenes" / "dam_break_2d.yaml"
REFDATA = [REPO / "bench" / "validation" / "refdata"]  # or --refdata DIR
A = 0.05715          # column width (m), 2.25 in
G = 9.81
SCENE_SPACING = 0.00143
SCENE_DT = 1.0e-4
T_FRONT_MAX = 3.0    # compare the front up to T = 3
TAU_HEIGHT_MAX = 3.0  # and the height up to tau = 3
N_SNAPSHOTS = 46
N2 = 2               # the column's height over its width (--n2)
# --variant NAME: the scheme choices of a named variant (wcsph scene), before any --set
VARIANTS = {
    "default": [],
    "antuono": ["scheme.diffusion=antuono"],
    "sun2017": ["scheme.shifting=sun2017"],
    "sun2017-local": ["scheme.shifting=sun2017", "scheme.shifting_speed=local"],
    "antuono+sun2017": ["scheme.diffusion=antuono", "scheme.shifting=sun2017"],
    "antuono+sun2017-local": ["scheme.diffusion=antuono", "scheme.shifting=sun2017",
                              "scheme.shifting_speed=local"],
}
SNAP = re.compile(r"_\d+\.h5$")  # a snapshot NAME_<step>.h5 (not NAME_solids.h5)


def snapshots(outdir):
    return sorted(f for f in glob.glob(str(outdir / "*.h5")) if SNAP.search(f))


def find_ref(name, user_dir):
    dirs = ([Path(user_dir)] if user_dir else []) + REFDATA
    for d in dirs:
        p = d / name
        if p.exists():
            return p
    sys.exit("reference file %s not found in %s" % (name, ", ".join(map(str, dirs))))


def read_ref(path):
    rows = [ln for ln in open(path) if not ln.startswith("#")]
    r = csv.reader(rows)
    next(r)
    return np.array([[float(v) for v in row[:2]] for row in r if row])


# The surge front, three ways (docs in the module docstring and bench/validation/README.md).
# x: fluid positions (n x 2), s: the spacing, R: the kernel support radius, V: particle
# volumes m/rho (or s^2 each). Each returns the front's x in metres (nan without one).
FRONT_DEFS = ("fraction", "neighbours", "max")
FRONT_MIN_NEIGHBOURS = 6   # --front-min-neighbours
FRACTION_LEVEL = 0.5       # the fluid fraction at the front


def wendland_c2_2d(r, support):
    """Wendland C2 in 2D with support radius R: 7/(pi R^2) (1 - r/R)^4 (1 + 4 r/R)."""
    u = np.clip(r / support, 0.0, 1.0)
    return 7.0 / (math.pi * support * support) * (1.0 - u) ** 4 * (1.0 + 4.0 * u)


def front_max(x, s):
    """The farthest fluid particle of the floor layer (y < s), plus s/2."""
    floor = x[:, 1] < s
    return x[floor, 0].max() + 0.5 * s if floor.any() else float("nan")


def front_neighbours(x, s, support, min_neighbours=None):
    """The farthest floor-layer particle (y < s) with at least min_neighbours other fluid
    particles within the kernel support, plus s/2: an isolated particle or a one-particle
    chain shot ahead of the surge is not the front."""
    k = FRONT_MIN_NEIGHBOURS if min_neighbours is None else min_neighbours
    floor = np.nonzero(x[:, 1] < s)[0]
    if not len(floor):
        return float("nan")
    band = x[x[:, 1] < s + support]          # every neighbour of a floor particle is here
    counts = np.zeros(len(floor), dtype=int)
    for i0 in range(0, len(floor), 256):     # brute force over the band, in blocks
        p = x[floor[i0:i0 + 256]]
        d2 = (p[:, None, 0] - band[None, :, 0]) ** 2 + (p[:, None, 1] - band[None, :, 1]) ** 2
        counts[i0:i0 + 256] = (d2 < support * support).sum(axis=1) - 1
    ok = floor[counts >= k]
    return x[ok, 0].max() + 0.5 * s if len(ok) else float("nan")


def floor_fraction(x, vol, support, xg):
    """phi(x_g) = sum_j V_j W(|(x_g, 0) - x_j|) over the fluid and its images in the floor
    (y = 0) and the back wall (x = 0): 1 on the floor under water deeper than the support,
    1/2 where a straight free surface meets it, 0 on dry floor."""
    near = x[:, 1] < support
    px, py, pv = x[near, 0], x[near, 1], vol[near]
    phi = np.zeros(len(xg))
    step = xg[1] - xg[0]
    for sx in (px, -px):                     # the fluid and its back-wall image
        lo = np.searchsorted(xg, sx - support)
        width = int(math.ceil(2 * support / step)) + 2
        idx = lo[:, None] + np.arange(width)[None, :]
        idx = np.minimum(idx, len(xg) - 1)
        r = np.hypot(xg[idx] - sx[:, None], py[:, None])
        w = np.where(r < support, wendland_c2_2d(r, support), 0.0) * pv[:, None]
        w[lo[:, None] + np.arange(width)[None, :] >= len(xg)] = 0.0
        np.add.at(phi, idx, 2.0 * w)         # x 2: the floor image is as far as the particle
    return phi


def front_fraction(x, s, support, vol=None, level=None):
    """Where the kernel-interpolated fluid fraction on the floor first falls below 1/2,
    scanning from the back wall (linear between grid points s/8 apart): the leading edge of
    the water that touches the floor, as a photograph shows it; detached drops ahead of it
    do not count."""
    lev = FRACTION_LEVEL if level is None else level
    if vol is None:
        vol = np.full(len(x), s * s)
    if not len(x):
        return float("nan")
    step = s / 8.0
    xg = np.arange(0.0, x[:, 0].max() + 2 * support + step, step)
    phi = floor_fraction(x, vol, support, xg)
    below = np.nonzero(phi < lev)[0]
    if not len(below) or below[0] == 0:
        return float("nan")
    i = below[0]
    f0, f1 = phi[i - 1], phi[i]
    return xg[i - 1] + step * (f0 - lev) / (f0 - f1)


def front_all(x, s, support, vol=None):
    return {"max": front_max(x, s), "neighbours": front_neighbours(x, s, support),
            "fraction": front_fraction(x, s, support, vol)}


def run_one(sph, n, spacing, outdir, sets, threads, scene=SCENE, reuse=False):
    """Runs the scene at spacing (or, with reuse, reads the snapshots a run left in outdir,
    however far it got); returns (wall seconds, steps, particles, curves)."""
    end = TAU_HEIGHT_MAX / math.sqrt(G / A)
    interval = end / N_SNAPSHOTS
    end += interval
    dt = SCENE_DT * spacing / SCENE_SPACING
    wall = float("nan")
    if not reuse:
        if outdir.exists():
            shutil.rmtree(outdir)
        cmd = [sph, "run", str(scene), "--out", str(outdir), "--quiet",
               "--set", "fluid.spacing=%.17g" % spacing,
               "--set", "integrator.dt=%.17g" % dt,
               "--set", "run.end_time=%.17g" % end,
               "--set", "output.interval=%.17g" % interval,
               "--set", "output.fields=[position,id,density,mass]"]
        if N2 != 2:
            cmd += ["--set", "fluid.blocks.0.hi=[%.17g, %.17g]" % (A, N2 * A)]
        for s in sets:
            cmd += ["--set", s]
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        t0 = time.time()
        p = subprocess.run(cmd, env=env, capture_output=True, text=True)
        wall = time.time() - t0
        if p.returncode != 0:
            sys.exit("run a/%s failed (exit %d): %s" % (n, p.returncode, p.stderr.strip()))
    rows = []
    steps = particles = 0
    for f in snapshots(outdir):
        try:
            h = h5py.File(f, "r")
        except OSError:  # a reused run's snapshot being written
            continue
        with h:
            t = float(h.attrs["time"])
            steps = max(steps, int(h.attrs["step"]))
            support = float(h.attrs["kernel_support"])
            pg = h["particles"]
            x = pg["position"][:]
            vol = pg["mass"][:] / pg["density"][:] if "mass" in pg and "density" in pg else None
            if "boundary" in pg:
                fluid = pg["boundary"][:] == 0
                x = x[fluid]
                vol = vol[fluid] if vol is not None else None
        particles = len(x)
        back = x[:, 0] < spacing
        fr = front_all(x, spacing, support, vol)
        hb = x[back, 1].max() + 0.5 * spacing if back.any() else 0.0
        rows.append((t, math.sqrt(N2) * t * math.sqrt(G / A), fr["max"] / A,
                     t * math.sqrt(G / A), hb / (N2 * A), fr["neighbours"] / A,
                     fr["fraction"] / A))
    if not rows:
        sys.exit("no snapshot in %s" % outdir)
    rows.sort()
    if reuse and rows[-1][0] < end * (1 - 1e-9):
        print("warning: a/%g reached t = %.4g s of %.4g (T = %.3f): compared up to there"
              % (n, rows[-1][0], end, rows[-1][1]))
    return wall, steps, particles, np.array(rows)


def rms_at(ref, sim_x, sim_y, xmax):
    sel = ref[:, 0] <= xmax
    r = ref[sel]
    ok = r[:, 0] <= sim_x.max()
    if not ok.all():
        print("warning: %d reference points beyond the simulated range" % (~ok).sum())
    d = np.interp(r[ok, 0], sim_x, sim_y) - r[ok, 1]
    return math.sqrt(np.mean(d ** 2)), int(ok.sum())


COL = {"max": 2, "neighbours": 5, "fraction": 6}  # the curve column of each front's Z
LABEL = {"max": "farthest floor particle", "neighbours": "farthest floor particle with "
         ">= %d neighbours" % FRONT_MIN_NEIGHBOURS, "fraction": "floor fluid fraction 1/2"}


def finite_curve(c, col):
    ok = np.isfinite(c[:, col])
    return c[ok, 1], c[ok, col]


def self_convergence(results, col, t_cap):
    """e_k = RMS over T in [0, t_max] of Z_k - Z_finest for each coarser run, and the
    least-squares slope of ln e_k against ln spacing_k."""
    tmax = min([t_cap] + [r["curves"][-1, 1] for r in results])
    tg = np.linspace(0, tmax, 61)
    zf = np.interp(tg, *finite_curve(results[-1]["curves"], col))
    ek = [math.sqrt(np.mean((np.interp(tg, *finite_curve(r["curves"], col)) - zf) ** 2))
          for r in results[:-1]]
    sk = [r["spacing"] for r in results[:-1]]
    order = float(np.polyfit(np.log(sk), np.log(ek), 1)[0]) if min(ek) > 0 else float("nan")
    return order, ek, tmax


def best_shift(ref, sim_t, sim_z, xmax):
    """The time shift T0 (the simulated curve delayed by T0, |T0| <= 0.5) that minimises the
    RMS against the experiment, on a grid of 0.005, and that RMS."""
    best = (float("inf"), 0.0)
    for t0 in np.arange(-0.5, 0.5 + 1e-9, 0.005):
        tr = ref[:, 0] - t0
        sel = (ref[:, 0] <= xmax) & (tr >= sim_t.min()) & (tr <= sim_t.max())
        d = np.interp(ref[sel, 0] - t0, sim_t, sim_z) - ref[sel, 1]
        e = math.sqrt(np.mean(d ** 2))
        if e < best[0]:
            best = (e, float(t0))
    return best[1], best[0]


def main():
    global N2, T_FRONT_MAX
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default="dam_break_front_out")
    ap.add_argument("--scene", default=str(SCENE), help="scene file (default %(default)s)")
    ap.add_argument("--resolutions", default="20,40,80,160",
                    help="column widths in spacings, a/N for each N (default 20,40,80,160)")
    ap.add_argument("--spacing", type=float, nargs="?", const=SCENE_SPACING, default=None,
                    help="one run at this spacing instead of --resolutions; without a value "
                    "the scene's, %g" % SCENE_SPACING)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--refdata", default=None, help="directory of the reference CSVs")
    ap.add_argument("--set", action="append", default=[], help="extra override for every run")
    ap.add_argument("--keep", action="store_true", help="keep the snapshots under runs/")
    ap.add_argument("--variant", default=None, choices=sorted(VARIANTS),
                    help="the scheme choices of a named variant (wcsph scene), before --set")
    ap.add_argument("--reuse", action="store_true",
                    help="run nothing: read the snapshots of earlier --keep runs in "
                    "OUT/runs/a_N (a run still going or stopped is compared up to its last)")
    ap.add_argument("--curves", default=None,
                    help="run nothing: take each resolution's curve from a curves CSV an "
                    "earlier run wrote (STEM_curves.csv)")
    ap.add_argument("--name", default="dam_break_front",
                    help="stem of the output files (default %(default)s)")
    ap.add_argument("--n2", type=int, default=2, choices=(1, 2),
                    help="column height over width: 2 (Tables 2 and 6) or 1 (square column)")
    ap.add_argument("--front", default="fraction", choices=FRONT_DEFS,
                    help="the front of the target rows (default %(default)s; every "
                    "definition's rows are written)")
    ap.add_argument("--t-max", type=float, default=T_FRONT_MAX,
                    help="compare the front on T in [0, T_MAX] (default %(default)s; a reused "
                    "run that stopped earlier lowers it for the self-convergence)")
    args = ap.parse_args()
    N2 = args.n2
    T_FRONT_MAX = args.t_max
    fsel = args.front

    if N2 == 2:
        front_ref = read_ref(find_ref("martin_moyce_1952_n2_2_front_table2.csv", args.refdata))
        height_ref = read_ref(find_ref("martin_moyce_1952_n2_2_height_table6.csv", args.refdata))
    else:
        front_ref = read_ref(find_ref("martin_moyce_1952_n2_1_front.csv", args.refdata))
        height_ref = read_ref(find_ref("martin_moyce_1952_n2_1_height.csv", args.refdata))
    if args.spacing:
        res = [(A / args.spacing, args.spacing)]
    else:
        res = [(float(v), A / float(v)) for v in args.resolutions.split(",")]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    results = []
    for n, s in res:
        d = out / "runs" / ("a_%g" % n)
        sets = (VARIANTS[args.variant] if args.variant else []) + args.set
        if args.curves:
            cv = np.genfromtxt(args.curves, delimiter=",", names=True)
            sel = cv["N"] == n
            if not sel.any():
                sys.exit("a/%g is not in %s" % (n, args.curves))
            nan = np.full(sel.sum(), np.nan)
            c = np.column_stack([cv[k][sel] if k in cv.dtype.names else nan
                                 for k in ("t", "T", "Z", "tau", "H", "Z_neighbours",
                                           "Z_fraction")])
            if not np.isfinite(c[:, COL[fsel]]).any():
                sys.exit("%s has no %s front (written before it existed): use --front max"
                         % (args.curves, fsel))
            wall, steps, particles = float("nan"), 0, 0
        else:
            wall, steps, particles, c = run_one(args.sph, n, s, d, sets, args.threads,
                                                args.scene, args.reuse)
        frms = {}
        for k, col in COL.items():
            if np.isfinite(c[:, col]).any():
                frms[k] = rms_at(front_ref, *finite_curve(c, col), T_FRONT_MAX)[0]
            else:
                frms[k] = float("nan")
        ef, nf = rms_at(front_ref, *finite_curve(c, COL[fsel]), T_FRONT_MAX)
        eh, nh = rms_at(height_ref, c[:, 3], c[:, 4], TAU_HEIGHT_MAX)
        results.append(dict(n=n, spacing=s, particles=particles, steps=steps, wall=wall,
                            front_rms=ef, front_points=nf, height_rms=eh, height_points=nh,
                            frms=frms, curves=c))
        print("a/%g: %d particles, %d steps, %.1f s, front RMS %.4f (%s; max %.4f, "
              "neighbours %.4f, fraction %.4f), height RMS %.4f"
              % (n, particles, steps, wall, ef, fsel, frms["max"], frms["neighbours"],
                 frms["fraction"], eh), flush=True)
        if not args.keep and not args.reuse and not args.curves:
            for f in snapshots(d):
                os.remove(f)

    with open(out / (args.name + "_curves.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["N", "spacing", "t", "T", "Z", "tau", "H", "Z_neighbours", "Z_fraction"])
        for r in results:
            for row in r["curves"]:
                w.writerow(["%g" % r["n"], "%.6g" % r["spacing"]] + ["%.6g" % v for v in row])
    with open(out / (args.name + "_errors.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["N", "spacing", "height_over_spacing", "particles", "steps", "wall_s",
                    "front_rms_Z", "front_points", "height_rms_H", "height_points",
                    "front_rms_Z_neighbours", "front_rms_Z_fraction"])
        for r in results:
            w.writerow(["%g" % r["n"], "%.6g" % r["spacing"], "%g" % (N2 * A / r["spacing"]),
                        r["particles"], r["steps"], "%.2f" % r["wall"],
                        "%.5f" % r["frms"]["max"], r["front_points"], "%.5f" % r["height_rms"],
                        r["height_points"], "%.5f" % r["frms"]["neighbours"],
                        "%.5f" % r["frms"]["fraction"]])

    conv = {}
    if len(results) >= 3:
        for k, col in COL.items():
            if all(np.isfinite(r["curves"][:, col]).any() for r in results):
                conv[k] = self_convergence(results, col, T_FRONT_MAX)

    fig, axs = plt.subplots(2, 2, figsize=(11, 9))
    (ax1, ax3), (ax2, ax4) = axs
    tt = np.linspace(0, T_FRONT_MAX + 0.5, 50)
    for ax, keys, title in ((ax1, ("fraction",), "front: floor fluid fraction 1/2"),
                            (ax3, ("max", "neighbours"),
                             "front: farthest floor particle (-), with >= %d neighbours (--)"
                             % FRONT_MIN_NEIGHBOURS)):
        for i, r in enumerate(results):
            for k in keys:
                lab = "a/%g %s (RMS %.3f)" % (r["n"], k, r["frms"][k])
                ax.plot(*finite_curve(r["curves"], COL[k]), "-" if k != "neighbours" else "--",
                        color="C%d" % i, label=lab)
        ax.plot(tt, 1 + 2 * tt, ":", color="grey", label="Ritter, Z = 1 + 2T")
        ax.plot(front_ref[:, 0], front_ref[:, 1], "ko",
                label="Martin & Moyce" + (", Table 2" if N2 == 2 else ", n^2 = 1"))
        ax.axvline(T_FRONT_MAX, color="grey", lw=0.5)
        ax.set_xlim(0, T_FRONT_MAX + 0.5)
        ax.set_ylim(0.9, 5)
        ax.set_xlabel("T = t sqrt(2g/a)" if N2 == 2 else "T = t sqrt(g/a)")
        ax.set_ylabel("Z = x/a")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    for r in results:
        c = r["curves"]
        ax2.plot(c[:, 3], c[:, 4], "-", label="SPH a/%g (RMS %.3f)" % (r["n"], r["height_rms"]))
    ax2.plot(height_ref[:, 0], height_ref[:, 1], "ko",
             label="Martin & Moyce" + (", Table 6" if N2 == 2 else ", n^2 = 1"))
    ax2.axvline(TAU_HEIGHT_MAX, color="grey", lw=0.5)
    ax2.set_xlim(0, TAU_HEIGHT_MAX + 0.5)
    ax2.set_xlabel("tau = t sqrt(g/a)")
    ax2.set_ylabel("H = h/(2a)" if N2 == 2 else "H = h/a")
    ax2.set_title("residual height at the back wall", fontsize=9)
    ax2.legend(fontsize=8)
    if conv:
        sk = np.array([r["spacing"] for r in results[:-1]]) / A
        for k, (order, ek, tmax) in conv.items():
            ax4.loglog(sk, ek, "o-", label="%s: order %.2f" % (k, order))
        e0 = max(v[1][0] for v in conv.values())
        ax4.loglog(sk, e0 * sk / sk[0], "k:", label="order 1")
        ax4.set_xlabel("spacing / a")
        ax4.set_ylabel("RMS of Z - Z(a/%g) on T in [0, %.3g]" % (results[-1]["n"], tmax))
        ax4.set_title("front self-convergence against the finest run", fontsize=9)
        ax4.legend(fontsize=8)
    else:
        ax4.axis("off")
    fig.tight_layout()
    fig.savefig(out / (args.name + ".png"), dpi=110)

    print()
    print("2D dam break, Martin & Moyce n^2 = %d (%s%s; particles = fluid particles; "
          "front: %s)" % (N2, Path(args.scene).name,
                          ", variant " + args.variant if args.variant else "", fsel))
    print("%6s %10s %8s %9s %7s %8s %11s %11s %11s %11s" % (
        "N", "spacing", "H/dx", "particles", "steps", "wall_s", "front_max", "front_nbrs",
        "front_frac", "height_RMS"))
    for r in results:
        print("%6g %10.5f %8.0f %9d %7d %8.1f %11.4f %11.4f %11.4f %11.4f"
              % (r["n"], r["spacing"], N2 * A / r["spacing"], r["particles"], r["steps"],
                 r["wall"], r["frms"]["max"], r["frms"]["neighbours"], r["frms"]["fraction"],
                 r["height_rms"]))
    if len(results) >= 2:
        ls = np.log([r["spacing"] for r in results])
        le = np.log([r["front_rms"] for r in results])
        lh = np.log([r["height_rms"] for r in results])
        pairs = ", ".join("%.2f" % ((le[i + 1] - le[i]) / (ls[i + 1] - ls[i]))
                          for i in range(len(ls) - 1))
        print("observed order of the front error (%s; slope of log RMS vs log spacing): "
              "%.2f (successive pairs: %s)" % (fsel, np.polyfit(ls, le, 1)[0], pairs))
        print("observed order of the height error: %.2f" % np.polyfit(ls, lh, 1)[0])
        print("(a positive order means the error falls as the spacing shrinks)")
        # Self-convergence: the experiment is not the converged solution of this model, so
        # the change between successive resolutions is printed too, on a common grid
        # T in [0, 3] (front) and tau in [0, 3] (height), or up to where the shortest
        # reused run stopped.
        tg = np.linspace(0, min([T_FRONT_MAX] + [r["curves"][-1, 1] for r in results]), 61)
        zs = [np.interp(tg, *finite_curve(r["curves"], COL[fsel])) for r in results]
        hs = [np.interp(tg, r["curves"][:, 3], r["curves"][:, 4]) for r in results]
        dz = [math.sqrt(np.mean((zs[i + 1] - zs[i]) ** 2)) for i in range(len(zs) - 1)]
        dh = [math.sqrt(np.mean((hs[i + 1] - hs[i]) ** 2)) for i in range(len(hs) - 1)]
        for i in range(len(dz)):
            print("change a/%g -> a/%g: front RMS %.4f in Z, height RMS %.4f in H"
                  % (results[i]["n"], results[i + 1]["n"], dz[i], dh[i]))
        for i in range(len(dz) - 1):
            q = results[i + 1]["spacing"] / results[i + 2]["spacing"]
            print("self-convergence order from a/%g, a/%g, a/%g: front %.2f, height %.2f"
                  % (results[i]["n"], results[i + 1]["n"], results[i + 2]["n"],
                     math.log(dz[i] / dz[i + 1]) / math.log(q),
                     math.log(dh[i] / dh[i + 1]) / math.log(q)))
    # The target rows use the --front definition; every definition's rows follow, suffixed.
    # The self-convergence order against the finest run: e_k = RMS over T in [0, T_max] of
    # Z_k - Z_finest for each coarser run k, the order the least-squares slope of ln e_k
    # against ln spacing_k. T_max is 3, or less when a reused run stopped early.
    rows = [("dam_break_2d", "front_definition", fsel, None, "info")]
    r = results[-1]
    # A reused run that stopped before T_max: its rows are written with pass = "partial".
    short = min(rk["curves"][-1, 1] for rk in results) < T_FRONT_MAX

    def verdict(ok):
        return "partial" if short else bool(ok)

    if fsel in conv:
        order, ek, tmax = conv[fsel]
        for rk, e in zip(results[:-1], ek):
            rows.append(("dam_break_2d", "front_error_vs_finest_a%g" % rk["n"], e, None, "info"))
        rows.append(("dam_break_2d", "front_self_convergence_order", order, 1.0,
                     verdict(order >= 1)))
        rows.append(("dam_break_2d", "front_self_convergence_t_max", float(tmax), None, "info"))
    rows.append(("dam_break_2d", "front_rms_finest", r["front_rms"], 0.10,
                 verdict(r["front_rms"] <= 0.10)))
    rows.append(("dam_break_2d", "front_rms_finest_points", float(r["front_points"]), None,
                 "info"))
    rows.append(("dam_break_2d", "front_rms_finest_t_reached", float(r["curves"][-1, 1]), None,
                 "info"))
    rows.append(("dam_break_2d", "finest_resolution_a_over_dx", float(r["n"]), None, "info"))
    rows.append(("dam_break_2d", "height_rms_finest", r["height_rms"], None, "info"))
    for k in FRONT_DEFS:
        if k in conv:
            order, ek, tmax = conv[k]
            for rk, e in zip(results[:-1], ek):
                rows.append(("dam_break_2d", "front_%s_error_vs_finest_a%g" % (k, rk["n"]), e,
                             None, "info"))
            rows.append(("dam_break_2d", "front_%s_self_convergence_order" % k, order, 1.0,
                         verdict(order >= 1)))
            # The order from the changes between successive runs, ln(d_k / d_k+1) / ln 2 with
            # d_k = RMS of Z_k+1 - Z_k on the same T window: it does not take the finest run
            # as exact, which the order against the finest does (with d ~ s^p that one reads
            # ln((4^p - 1) / (2^p - 1)) / ln 2 > p from three runs).
            tg = np.linspace(0, tmax, 61)
            zs = [np.interp(tg, *finite_curve(rk["curves"], COL[k])) for rk in results]
            dz = [math.sqrt(np.mean((zs[i + 1] - zs[i]) ** 2)) for i in range(len(zs) - 1)]
            for i in range(len(dz) - 1):
                q = math.log(dz[i] / dz[i + 1]) / math.log(results[i + 1]["spacing"]
                                                           / results[i + 2]["spacing"])
                rows.append(("dam_break_2d", "front_%s_successive_order_a%g_a%g_a%g"
                             % (k, results[i]["n"], results[i + 1]["n"], results[i + 2]["n"]),
                             q, None, "info"))
                print("front (%s): successive-change order from a/%g, a/%g, a/%g on T in "
                      "[0, %.3g]: %.2f" % (k, results[i]["n"], results[i + 1]["n"],
                                           results[i + 2]["n"], tmax, q))
            print("front (%s): errors against a/%g on T in [0, %.3g]: %s; self-convergence "
                  "order %.2f (target >= 1) -> %s"
                  % (k, r["n"], tmax, ", ".join("a/%g %.4f" % (rk["n"], e)
                                                for rk, e in zip(results[:-1], ek)),
                     order, "PARTIAL" if short else "PASS" if order >= 1 else "MISS"))
        e = r["frms"][k]
        if not math.isfinite(e):
            continue
        rows.append(("dam_break_2d", "front_%s_rms_finest" % k, e, 0.10, verdict(e <= 0.10)))
        st, sz = finite_curve(r["curves"], COL[k])
        sel = front_ref[:, 0] <= min(T_FRONT_MAX, st.max())
        bias = float(np.mean(np.interp(front_ref[sel, 0], st, sz) - front_ref[sel, 1]))
        t0, e0 = best_shift(front_ref, st, sz, T_FRONT_MAX)
        rows.append(("dam_break_2d", "front_%s_bias_finest" % k, bias, None, "info"))
        rows.append(("dam_break_2d", "front_%s_time_shift_T" % k, t0, None, "info"))
        rows.append(("dam_break_2d", "front_%s_rms_finest_shifted" % k, e0, None, "info"))
        print("front (%s) of a/%g against the experiment: RMS %.4f (target <= 0.10) -> %s; "
              "mean of simulated - measured %+.4f; delayed by T0 = %.3f: RMS %.4f"
              % (k, r["n"], e, "PARTIAL" if short else "PASS" if e <= 0.10 else "MISS", bias,
                 t0, e0))
    print("finest run a/%g: front (%s) RMS %.4f against the experiment (target <= 0.10) -> %s"
          % (r["n"], fsel, r["front_rms"],
             "PARTIAL" if short else "PASS" if r["front_rms"] <= 0.10 else "MISS"))
    write_summary(out / (args.name + "_summary.csv"), rows)


if __name__ == "__main__":
    main()
