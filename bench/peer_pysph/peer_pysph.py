#!/usr/bin/python3
"""Side by side with PySPH: the same dam breaks, throughput and 2D front accuracy.

Runs, in one invocation, for each case:
  3d  PySPH 1.0b2's example dam_break_3d (SPHERIC test 2 tank with the box obstacle,
      dx = 0.02 m, 80 703 fluid particles, WendlandQuintic, EPEC integrator) for a fixed
      number of steps with no output, and libsph on scenes/pysph_dam_break_3d.yaml (the same
      particles, h, rho_0, c_0, alpha, dt; wendland_c2, the same function as PySPH's
      WendlandQuintic; dynamic boundary particles; midpoint integrator; no XSPH, see the
      scene) for the same steps;
  2d  PySPH's example dam_break_2d (a column a = 1 m wide and 2a high, dx = 0.03 m,
      2 278 fluid particles, PEC integrator) to T = t sqrt(2 g / a) = 3.1 with a snapshot
      every 100 steps, and libsph on scenes/pysph_dam_break_2d.yaml (leapfrog) likewise;
      then both codes' surge fronts against Martin & Moyce (1952), n^2 = 2.

Both codes run with a fixed dt (PySPH: --no-adaptive-timestep --n-damp 0 --timestep, the
example's own starting dt) and OMP_NUM_THREADS = --threads (1 by default; PySPH serial,
without --openmp, unless --pysph-openmp). Before the timed runs each code makes a one-step
warm-up run, which for PySPH compiles the example's generated code into its cache
(~/.pysph); the warm-up's wall time is reported, not counted.

Figures per run:
  wall        whole-process wall-clock seconds (start-up, set-up, stepping, output)
  solver      seconds of the stepping alone: PySPH's own 'Run took' (its solve(), which
              includes the EPEC integrator's one initial rate evaluation and the output
              files); libsph's energy-log wall_seconds summed over the steps
  fps/s/core  fluid particles x steps / seconds / threads, from solver and from wall
  ratio       libsph fps/s/core over PySPH's (above 1: libsph faster)
  front RMS   (2d) RMS of Z_sim - Z_measured at Martin & Moyce's Table 2 points with T <= 3
              (rms_at of bench/validation/dam_break_front.py); the front is the largest x
              of fluid particles within --floor-band spacings of the floor (default 2)
              plus half a spacing, measured from the back wall: Z = x_front / a with
              a = 1 m, the example's column width. Both codes' wall faces are at 0.015 m,
              half a spacing inside the first layer of wall particles (x = 0, y = 0),
              which is where dam_break_front.py's domain faces are. Its one-spacing floor
              layer (RMS also reported) misses the surge over wall particles, which rides
              1.5 to 2 spacings above them (README.md).
  other load  cores that other processes used during the run (/proc/stat minus this
              run's own CPU time): the measurement is unreliable when it is not near 0

Writes to --out (default bench/results): peer_pysph.csv (one row per case and code),
peer_pysph_fronts.csv (t, T, Z, one-spacing Z of each code's 2D snapshots),
peer_pysph_front.png and
peer_pysph.txt (what was printed). Runs go to --work (default /tmp/peer_pysph_work); the
snapshots are removed at the end unless --keep. Exit status 0 unless a run failed.

usage: peer_pysph.py [--venv /tmp/pysph-venv] [--sph BUILD/drivers/sph] [--out DIR]
                     [--work DIR] [--cases 3d,2d] [--codes pysph,libsph] [--steps-3d 200]
                     [--steps-2d 9000] [--threads 1] [--pysph-openmp] [--floor-band 2]
                     [--no-warmup] [--keep]
"""
import argparse
import csv
import glob
import importlib.util
import math
import os
import platform
import re
import resource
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

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
G = 9.81

sys.dont_write_bytecode = True  # no cache files beside the imported script
_spec = importlib.util.spec_from_file_location(
    "dam_break_front", REPO / "bench" / "validation" / "dam_break_front.py")
dbf = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(dbf)


def example_dt_3d(dx=0.02, hdx=1.3):
    """dam_break_3d.py: dt = 0.25 h0 / (1.1 c0), c0 = 10 sqrt(2 g 0.55)."""
    co = 10.0 * math.sqrt(2 * 9.81 * 0.55)
    return 0.25 * (dx * hdx) / (1.1 * co)


def example_dt_2d(dx=0.03, hdx=1.3):
    """dam_break_2d.py: dt = 0.125 h / c0, c0 = 10 sqrt(2 g 2)."""
    co = 10.0 * math.sqrt(2 * 9.81 * 2.0)
    return 0.125 * (hdx * dx) / co


CASES = {
    "3d": dict(example="dam_break_3d", scene=HERE / "scenes" / "pysph_dam_break_3d.yaml",
               dx=0.02, dt=example_dt_3d(), snapshot_every=0,
               desc="3D dam break, SPHERIC test 2 tank with obstacle, dx = 0.02 m"),
    "2d": dict(example="dam_break_2d", scene=HERE / "scenes" / "pysph_dam_break_2d.yaml",
               dx=0.03, dt=example_dt_2d(), snapshot_every=100, a=1.0, wall=0.015,
               desc="2D dam break, column 1 x 2 m (n^2 = 2), dx = 0.03 m"),
}
T_FRONT_MAX = dbf.T_FRONT_MAX  # 3


def machine():
    model = "unknown"
    try:
        for ln in open("/proc/cpuinfo"):
            if ln.startswith("model name"):
                model = ln.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return model, os.cpu_count() or 1


def proc_stat_busy():
    """Busy CPU seconds of the whole machine so far (all cores)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    hz = os.sysconf("SC_CLK_TCK")
    idle = v[3] + (v[4] if len(v) > 4 else 0)
    return (sum(v[:8]) - idle) / hz


def timed(cmd, env, log):
    """Runs cmd with its output to log; returns (exit code, wall s, other load in cores)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    b0 = proc_stat_busy()
    t0 = time.perf_counter()
    with open(log, "w") as f:
        p = subprocess.run(cmd, env=env, stdout=f, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - t0
    b1 = proc_stat_busy()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    own = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    other = max(0.0, (b1 - b0) - own) / wall if wall > 0 else 0.0
    return p.returncode, wall, other


def tail(path, n=15):
    try:
        return "".join(open(path, errors="replace").readlines()[-n:])
    except OSError:
        return ""


def front_z(x, y, s, wall, a, band=1.0):
    """Z = x_front / a: x_front = largest x of the particles within `band` spacings s of the
    floor, plus s / 2, measured from the back wall. With band = 1 this is the definition of
    dam_break_front.py, whose domain faces (x = 0, y = 0) are here the wall faces at `wall`."""
    floor = (y - wall) < band * s
    if not floor.any():
        return float("nan")
    return (x[floor].max() + 0.5 * s - wall) / a


def front_row(t, x, y, c, band):
    """(t, T, Z with the chosen floor band, Z with the one-spacing band)."""
    return (t, t * math.sqrt(2 * G / c["a"]),
            front_z(x, y, c["dx"], c["wall"], c["a"], band),
            front_z(x, y, c["dx"], c["wall"], c["a"], 1.0))


# ---------------------------------------------------------------------------------- PySPH

def run_pysph(case, c, steps, args, env, work):
    py = str(Path(args.venv) / "bin" / "python")
    runner = str(HERE / "pysph_run.py")
    d = work / ("pysph_" + case)
    common = ["--no-adaptive-timestep", "--n-damp", "0", "--timestep", "%.17g" % c["dt"]]
    if args.pysph_openmp:
        common.append("--openmp")
    res = dict(code="pysph", case=case)
    if not args.no_warmup:
        wd = work / ("pysph_%s_warmup" % case)
        shutil.rmtree(wd, ignore_errors=True)
        cmd = [py, runner, "run", c["example"], "--max-steps", "1", "--disable-output",
               "-d", str(wd)] + common
        rc, w, _ = timed(cmd, env, work / ("pysph_%s_warmup.log" % case))
        res["warmup_wall_s"] = w
        if rc != 0:
            res["error"] = "warm-up failed (exit %d):\n%s" % (
                rc, tail(work / ("pysph_%s_warmup.log" % case)))
            return res
    shutil.rmtree(d, ignore_errors=True)
    cmd = [py, runner, "run", c["example"], "--max-steps", str(steps), "-d", str(d)] + common
    if c["snapshot_every"]:
        cmd += ["--pfreq", str(c["snapshot_every"])]
    else:
        cmd += ["--disable-output"]
    log = work / ("pysph_%s.log" % case)
    print("  PySPH:  %s" % " ".join(cmd[2:]), flush=True)
    rc, wall, other = timed(cmd, env, log)
    res.update(wall_s=wall, other_load=other, command=" ".join(cmd))
    if rc != 0:
        res["error"] = "exit %d:\n%s" % (rc, tail(log))
        return res
    text = open(log, errors="replace").read()
    m = re.search(r"Run took: ([0-9.eE+-]+) secs", text)
    res["solver_s"] = float(m.group(1)) if m else float("nan")
    m = re.search(r"Setup took: ([0-9.eE+-]+) secs", text)
    res["setup_s"] = float(m.group(1)) if m else float("nan")
    counts = dict(re.findall(r"^\s+(\w+): (\d+)$", text.split("No of particles:", 1)[-1]
                             .split("-----", 1)[0], re.M))
    res["fluid"] = int(counts.get("fluid", 0))
    res["total"] = int(counts.get("Total", 0))
    # Steps and rate evaluations from PySPH's profile (written with every run).
    prof = {}
    with open(d / "profile_info.csv") as f:
        for row in csv.DictReader(f):
            if row["level"] == "0":
                prof[row["function"]] = int(row["calls"])
    res["steps"] = prof.get("Integrator.stage2", 0)
    evals = prof.get("acceleration_eval_0", 0)
    res["evals_per_step"] = evals / res["steps"] if res["steps"] else float("nan")
    res["initial_evals"] = prof.get("Integrator.initial_acceleration", 0)
    res["t_end"] = res["steps"] * c["dt"]
    if c["snapshot_every"]:
        dump = work / ("pysph_%s_fronts.npz" % case)
        p = subprocess.run([py, runner, "dump", str(d), str(dump), "fluid"], env=env,
                           capture_output=True, text=True)
        if p.returncode != 0:
            res["error"] = "reading PySPH's output failed:\n" + p.stderr[-2000:]
            return res
        z = np.load(dump)
        rows, off = [], 0
        for t, n in zip(z["t"], z["n"]):
            x, y = z["x"][off:off + n], z["y"][off:off + n]
            off += n
            rows.append(front_row(t, x, y, c, args.floor_band))
        rows.sort()
        res["curve"] = np.array(rows)
        res["t_end"] = float(z["t"].max())
    return res


# --------------------------------------------------------------------------------- libsph

def read_energy_wall(path):
    tot = 0.0
    with open(path) as f:
        for row in csv.DictReader(f):
            if int(row["step"]) >= 1:
                tot += float(row["wall_seconds"])
    return tot


def run_libsph(case, c, steps, args, env, work):
    d = work / ("libsph_" + case)
    res = dict(code="libsph", case=case)
    base = [args.sph, "run", str(c["scene"]), "--quiet",
            "--set", "integrator.dt=%.17g" % c["dt"],
            "--set", "output.fields=[position,id,boundary]"]
    if not args.no_warmup:
        wd = work / ("libsph_%s_warmup" % case)
        shutil.rmtree(wd, ignore_errors=True)
        rc, w, _ = timed(base + ["--out", str(wd), "--steps", "1"], env,
                         work / ("libsph_%s_warmup.log" % case))
        res["warmup_wall_s"] = w
        shutil.rmtree(wd, ignore_errors=True)
        if rc != 0:
            res["error"] = "warm-up failed (exit %d):\n%s" % (
                rc, tail(work / ("libsph_%s_warmup.log" % case)))
            return res
    shutil.rmtree(d, ignore_errors=True)
    cmd = base + ["--out", str(d), "--steps", str(steps)]
    if c["snapshot_every"]:
        cmd += ["--snapshot-every", str(c["snapshot_every"])]
    log = work / ("libsph_%s.log" % case)
    print("  libsph: %s" % " ".join(cmd[1:]), flush=True)
    rc, wall, other = timed(cmd, env, log)
    res.update(wall_s=wall, other_load=other, command=" ".join(cmd))
    if rc != 0:
        res["error"] = "exit %d:\n%s" % (rc, tail(log))
        return res
    snaps = sorted(glob.glob(str(d / "*_[0-9][0-9][0-9][0-9][0-9][0-9].h5")))
    name = Path(snaps[-1]).name.rsplit("_", 1)[0]
    res["solver_s"] = read_energy_wall(d / (name + "_energy.csv"))
    res["setup_s"] = wall - res["solver_s"]
    rows = []
    for f in snaps:
        with h5py.File(f, "r") as h:
            t = float(h.attrs["time"])
            step = int(h.attrs["step"])
            x = h["particles/position"][:]
            fl = (h["particles/boundary"][:] == 0) if "boundary" in h["particles"] \
                else np.ones(len(x), bool)
        if f == snaps[-1]:
            res["steps"], res["t_end"] = step, t
            res["fluid"], res["total"] = int(fl.sum()), len(x)
        if c["snapshot_every"]:
            xf = x[fl]
            rows.append(front_row(t, xf[:, 0], xf[:, 1], c, args.floor_band))
    with open(d / (name + "_used.yaml")) as f:
        integ = re.search(r"^integrator:\s*\n(?:\s+.*\n)*?\s+name:\s*(\S+)", f.read(), re.M)
    integ = integ.group(1) if integ else "?"
    res["integrator"] = integ
    res["evals_per_step"] = {"euler": 1, "leapfrog": 1, "energy-bounded": 1, "midpoint": 2,
                             "modified-euler": 2, "rk4": 4}.get(integ, float("nan"))
    res["initial_evals"] = 0
    if c["snapshot_every"]:
        rows.sort()
        res["curve"] = np.array(rows)
    return res


# ----------------------------------------------------------------------------------- main

def fps(r, key, threads):
    s = r.get(key)
    if not s or not r.get("steps") or not s > 0:
        return float("nan")
    return r["fluid"] * r["steps"] / s / threads


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--venv", default="/tmp/pysph-venv",
                    help="virtual environment with PySPH 1.0b2 (setup_venv.sh)")
    ap.add_argument("--sph", default=str(REPO / "build" / "drivers" / "sph"))
    ap.add_argument("--out", default=str(REPO / "bench" / "results"))
    ap.add_argument("--work", default="/tmp/peer_pysph_work")
    ap.add_argument("--cases", default="3d,2d")
    ap.add_argument("--codes", default="pysph,libsph")
    ap.add_argument("--steps-3d", type=int, default=200)
    ap.add_argument("--steps-2d", type=int, default=9000,
                    help="9000 steps of 7.78e-5 s reach T = 3.10 (default)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--floor-band", type=float, default=2.0,
                    help="height of the floor layer for the front, in spacings above the "
                    "wall face (default 2; 1 is dam_break_front.py's, also reported)")
    ap.add_argument("--pysph-openmp", action="store_true",
                    help="run PySPH with --openmp (and OMP_WAIT_POLICY=passive)")
    ap.add_argument("--no-warmup", action="store_true")
    ap.add_argument("--keep", action="store_true", help="keep the runs' snapshots in --work")
    args = ap.parse_args()

    cases = [k for k in args.cases.split(",") if k]
    codes = [k for k in args.codes.split(",") if k]
    for k in cases:
        if k not in CASES:
            sys.exit("unknown case %s (3d, 2d)" % k)
    for k in codes:
        if k not in ("pysph", "libsph"):
            sys.exit("unknown code %s (pysph, libsph)" % k)
    if "pysph" in codes and not (Path(args.venv) / "bin" / "python").exists():
        sys.exit("no PySPH environment at %s: run bench/peer_pysph/setup_venv.sh %s"
                 % (args.venv, args.venv))
    if "libsph" in codes and not os.access(args.sph, os.X_OK):
        sys.exit("no sph program at %s (--sph)" % args.sph)
    out, work = Path(args.out), Path(args.work)
    out.mkdir(parents=True, exist_ok=True)
    work.mkdir(parents=True, exist_ok=True)
    steps = {"3d": args.steps_3d, "2d": args.steps_2d}

    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    if args.pysph_openmp:
        env["OMP_WAIT_POLICY"] = "passive"
    model, ncpu = machine()
    versions = {}
    if "pysph" in codes:
        versions["pysph"] = subprocess.run(
            [str(Path(args.venv) / "bin" / "python"), "-c",
             "import pysph; print(pysph.__version__)"],
            capture_output=True, text=True).stdout.strip()
    if "libsph" in codes:
        versions["libsph"] = subprocess.run([args.sph, "--version"], capture_output=True,
                                            text=True).stdout.strip()
    lines = []

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    threads_note = ("PySPH with --openmp, OMP_WAIT_POLICY=passive" if args.pysph_openmp
                    else "PySPH serial, without --openmp")
    say("machine: %s, %d logical CPUs, %s, Python %s" % (model, ncpu, platform.machine(),
                                                         platform.python_version()))
    say("threads: %d for both codes (OMP_NUM_THREADS=%d; %s)"
        % (args.threads, args.threads, threads_note))
    say("versions: " + ", ".join("%s %s" % kv for kv in versions.items()))

    results = []
    failed = False
    for case in cases:
        c = CASES[case]
        say()
        say("%s: %s, dt = %.6g s fixed, %d steps" % (case, c["desc"], c["dt"], steps[case]))
        for code in codes:
            fn = run_pysph if code == "pysph" else run_libsph
            r = fn(case, c, steps[case], args, env, work)
            r["case"] = case
            results.append(r)
            if "error" in r:
                failed = True
                say("  %s failed: %s" % (code, r["error"].strip()))
                continue
            r["fps_solver"] = fps(r, "solver_s", args.threads)
            r["fps_wall"] = fps(r, "wall_s", args.threads)
            if "curve" in r:
                r["front_rms"], r["front_points"] = dbf.rms_at(
                    front_ref, r["curve"][:, 1], r["curve"][:, 2], T_FRONT_MAX)
                r["front_rms_1s"], _ = dbf.rms_at(
                    front_ref, r["curve"][:, 1], r["curve"][:, 3], T_FRONT_MAX)
            say("  %-6s %d fluid of %d particles, %d steps (%g rate evaluations a step), "
                "t = %.4f s; wall %.1f s (warm-up %.1f s), solver %.1f s; "
                "%.3g fluid-particle-steps/s/core (solver), %.3g (wall); "
                "other load %.2f cores%s"
                % (code, r["fluid"], r["total"], r["steps"], r["evals_per_step"], r["t_end"],
                   r["wall_s"], r.get("warmup_wall_s", float("nan")), r["solver_s"],
                   r["fps_solver"], r["fps_wall"], r["other_load"],
                   ("; front RMS %.4f (%d points; %.4f with a one-spacing floor layer)"
                    % (r["front_rms"], r["front_points"], r["front_rms_1s"])
                    if "front_rms" in r else "")))

    # ratio libsph / PySPH per case
    by = {(r["case"], r["code"]): r for r in results if "error" not in r}
    for case in cases:
        lp, py = by.get((case, "libsph")), by.get((case, "pysph"))
        if lp and py:
            for r in (lp, py):
                r["ratio_solver"] = lp["fps_solver"] / py["fps_solver"]
                r["ratio_wall"] = lp["fps_wall"] / py["fps_wall"]

    if "2d" in cases:
        write_fronts(out, results, args.floor_band)
    with open(out / "peer_pysph.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "code", "version", "machine", "threads", "fluid_particles",
                    "total_particles", "steps", "dt_s", "t_end_s", "rate_evals_per_step",
                    "wall_s", "solver_s", "warmup_wall_s",
                    "fluid_particle_steps_per_s_per_core_solver",
                    "fluid_particle_steps_per_s_per_core_wall",
                    "ratio_libsph_over_pysph_solver",
                    "ratio_libsph_over_pysph_wall", "front_floor_band_spacings", "front_rms_Z",
                    "front_points", "front_rms_Z_one_spacing_band",
                    "other_load_cores", "error"])
        for r in results:
            g = r.get
            w.writerow([r["case"], r["code"], versions.get(r["code"], ""), model, args.threads,
                        g("fluid", ""), g("total", ""), g("steps", ""),
                        "%.17g" % CASES[r["case"]]["dt"], fmt(g("t_end"), "%.6g"),
                        fmt(g("evals_per_step"), "%g"), fmt(g("wall_s"), "%.3f"),
                        fmt(g("solver_s"), "%.3f"), fmt(g("warmup_wall_s"), "%.3f"),
                        fmt(g("fps_solver"), "%.4g"), fmt(g("fps_wall"), "%.4g"),
                        fmt(g("ratio_solver"), "%.3f"), fmt(g("ratio_wall"), "%.3f"),
                        "%g" % args.floor_band if "front_rms" in r else "",
                        fmt(g("front_rms"), "%.5f"), g("front_points", ""),
                        fmt(g("front_rms_1s"), "%.5f"),
                        fmt(g("other_load"), "%.2f"),
                        (g("error") or "").strip().splitlines()[0] if g("error") else ""])

    say()
    say("peer comparison, %s, %d logical CPUs, %d thread(s) each (per-core figures divide "
        "by the threads)" % (model, ncpu, args.threads))
    say("%-4s %-7s %9s %7s %9s %9s %13s %14s %7s %10s %10s" % (
        "case", "code", "fluid", "steps", "wall_s", "solver_s", "fps/core(slv)",
        "fps/core(wall)", "ratio", "front_RMS", "RMS(1 s)"))
    for case in cases:
        for code in codes:
            r = by.get((case, code))
            if not r:
                say("%-4s %-7s failed" % (case, code))
                continue
            say("%-4s %-7s %9d %7d %9.1f %9.1f %13.3g %14.3g %7s %10s %10s" % (
                case, code, r["fluid"], r["steps"], r["wall_s"], r["solver_s"],
                r["fps_solver"], r["fps_wall"],
                fmt(r.get("ratio_solver"), "%.2f") or "-",
                fmt(r.get("front_rms"), "%.4f") or "-",
                fmt(r.get("front_rms_1s"), "%.4f") or "-"))
    rw = ", ".join("%s %s" % (case, fmt(by[(case, "libsph")]["ratio_wall"], "%.2f"))
                   for case in cases
                   if (case, "libsph") in by and "ratio_wall" in by[(case, "libsph")])
    if rw:
        say("ratio = libsph / PySPH fluid-particle-steps per second per core, from the solver "
            "times (from the wall times: %s)" % rw)
    if "2d" in cases:
        say("front_RMS: Z against Martin & Moyce (T <= 3), floor layer %g spacings above the "
            "floor's wall face; RMS(1 s): a one-spacing layer (dam_break_front.py's)"
            % args.floor_band)
    for case in cases:
        for code in codes:
            r = by.get((case, code))
            if r and r["other_load"] > 0.25:
                say("warning: other processes used %.2f cores during %s %s: the times are "
                    "not those of a quiet machine" % (r["other_load"], case, code))
    with open(out / "peer_pysph.txt", "w") as f:
        f.write("\n".join(lines) + "\n")
    if not args.keep:
        for r in results:
            d = work / ("%s_%s" % (r["code"], r["case"]))
            for pat in ("*.h5", "*.npz"):
                for f in glob.glob(str(d / pat)):
                    os.remove(f)
    sys.exit(1 if failed else 0)


def fmt(v, f):
    if v is None or v == "" or (isinstance(v, float) and math.isnan(v)):
        return ""
    return f % v


front_ref = dbf.read_ref(dbf.find_ref("martin_moyce_1952_n2_2_front_table2.csv", None))


def write_fronts(out, results, band):
    curves = [r for r in results if r["case"] == "2d" and "curve" in r]
    with open(out / "peer_pysph_fronts.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["code", "t", "T", "Z", "Z_one_spacing_band"])
        for r in curves:
            for t, T, Z, Z1 in r["curve"]:
                w.writerow([r["code"], "%.6g" % t, "%.6g" % T, "%.6g" % Z, "%.6g" % Z1])
    fig, ax = plt.subplots(figsize=(10, 4.8))
    style = {"pysph": ("tab:orange", "PySPH 1.0b2 dam_break_2d (PEC)"),
             "libsph": ("tab:blue", "libsph wcsph (leapfrog)")}
    for r in curves:
        col, lab = style[r["code"]]
        ax.plot(r["curve"][:, 1], r["curve"][:, 2], "-", color=col,
                label="%s, RMS %.3f" % (lab, r["front_rms"]))
        ax.plot(r["curve"][:, 1], r["curve"][:, 3], "--", color=col, lw=0.8,
                label="same, one-spacing floor layer, RMS %.3f" % r["front_rms_1s"])
    tt = np.linspace(0, T_FRONT_MAX + 0.5, 50)
    ax.plot(tt, 1 + 2 * tt, ":", color="grey", label="Ritter, Z = 1 + 2T")
    ax.plot(front_ref[:, 0], front_ref[:, 1], "ko", label="Martin & Moyce 1952, Table 2")
    ax.axvline(T_FRONT_MAX, color="grey", lw=0.5)
    ax.set_xlim(0, T_FRONT_MAX + 0.3)
    ax.set_ylim(0.9, 5)
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = x/a")
    ax.set_title("2D dam break, n^2 = 2, a = 1 m, dx = 0.03 m\n"
                 "front: floor layer %g spacings high (dashed: 1)" % band, fontsize=10)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.tight_layout()
    fig.savefig(out / "peer_pysph_front.png", dpi=120)


if __name__ == "__main__":
    main()
