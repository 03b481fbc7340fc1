#!/usr/bin/env python3
"""Golden state hashes: a regression guard that a change meant to alter no result alters none.

Every shipped scene (drivers/scenes/*.yaml), and the VARIANTS below (shipped scenes with
--set overrides, so that every integrator, both schemes and the optional terms are covered),
runs a fixed number of steps; the state at the
last step (every dataset under /particles and every numeric snapshot attribute) and the
energy log (every column except the wall-clock seconds and the rank bookkeeping, which
depend on the machine and the layout) are hashed with SHA-256. `check` compares against
tests/golden/hashes.txt; the same list must hold serially, with 2 threads and under 3 MPI
ranks, because the library's results do not depend on the thread or rank count.

The hashes are of this build's floating-point results: a different compiler, flag or ISA may
legitimately change them. Regenerate them only when a change is meant to alter results, and
say why in the commit message:

    /usr/bin/python3 tests/golden/golden.py regen --sph build/drivers/sph

(run from the repository root on a Release build). Uses Debian's python3-h5py and numpy.
"""
import argparse
import csv
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
STEPS = 20
# Variants of shipped scenes, so that every integrator runs under both schemes and the
# paths the shipped scenes do not take (the multi-stage integrators with the continuity
# density, dynamic walls, XSPH with internal energy and the colour field) are guarded too.
VARIANTS = [
    ("block_in_box", "modified-euler", ["integrator.name=modified-euler"]),
    ("block_in_box", "midpoint", ["integrator.name=midpoint"]),
    ("block_in_box", "rk4", ["integrator.name=rk4"]),
    ("block_in_box", "leapfrog", ["integrator.name=leapfrog"]),
    ("viscous_block", "all_terms", ["physics.xsph=true", "physics.surface=true"]),
    ("dam_break_2d_wcsph", "modified-euler", ["integrator.name=modified-euler"]),
    ("dam_break_2d_wcsph", "midpoint", ["integrator.name=midpoint"]),
    ("dam_break_2d_wcsph", "rk4", ["integrator.name=rk4"]),
    ("dam_break_2d_wcsph", "energy-bounded", ["integrator.name=energy-bounded"]),
    ("dam_break_2d_wcsph", "dynamic_leapfrog", ["boundary.particles=dynamic",
                                                "integrator.name=leapfrog"]),
    ("hydrostatic_tank_wcsph", "summation_rk4", ["scheme.density=summation",
                                                 "scheme.hydrostatic_start=false",
                                                 "integrator.name=rk4"]),
    # motion: a flap (rotation about a hinge) at the stage times of rk4, and a piston with
    # dynamic walls under the internal energy
    ("wave_flume_2d", "flap_rk4", ["boundary.motions.0.kind=sine",
                                   "boundary.motions.0.amplitude=[0, 0]",
                                   "boundary.motions.0.angle_amplitude=0.2",
                                   "boundary.motions.0.pivot=[0.18, 0]",
                                   "integrator.name=rk4"]),
    ("wave_flume_2d", "dynamic_energy", ["boundary.particles=dynamic",
                                         "physics.internal_energy=true"]),
]
# Columns of the energy log that describe the machine or the layout, not the state.
CSV_SKIP = {"wall_seconds", "ranks", "imbalance"}
# Attributes that name the build or describe the scene's text rather than hold state: the
# resolved scene's text (and its digest) gains a line whenever a key is added to the key
# table, which changes no result.
ATTR_SKIP = {"version", "scene_text", "scene_hash"}


def hash_snapshot(path, h, ignore=()):
    with h5py.File(path, "r") as f:
        for name in sorted(f.attrs):
            if name in ATTR_SKIP or name in ignore:
                continue
            v = np.asarray(f.attrs[name])
            if v.dtype.kind in "iuf":
                h.update(name.encode())
                h.update(np.ascontiguousarray(v.astype(v.dtype.newbyteorder("<"))).tobytes())
            elif v.dtype.kind in "SOU":
                h.update(name.encode())
                h.update(str(f.attrs[name]).encode())
        grp = f["particles"]
        for name in sorted(grp):
            d = np.asarray(grp[name][...])
            h.update(name.encode())
            h.update(str(d.shape).encode())
            h.update(np.ascontiguousarray(d.astype(d.dtype.newbyteorder("<"))).tobytes())


def hash_energy_log(path, h):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if c not in CSV_SKIP]
    for r in rows:
        h.update((",".join(r[i] for i in keep) + "\n").encode())


def run_scene(sph, scene, out, threads, ranks, ignore=(), sets=()):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    # hwloc without its GL component: under MPI it connects to every X display it finds (:0,
    # :1, ...), and one that another test's Xvfb takes down mid-connection ends the rank.
    env["HWLOC_COMPONENTS"] = "-gl"
    cmd = [sph, "run", scene, "--steps", str(STEPS), "--snapshot-every", str(STEPS),
           "--out", out, "--quiet"]
    for kv in sets:
        cmd += ["--set", kv]
    if ranks > 1:
        cmd = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none",
               "-n", str(ranks)] + cmd
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        raise RuntimeError("%s exited %d:\n%s" % (" ".join(cmd), r.returncode, r.stdout))
    name = os.path.splitext(os.path.basename(scene))[0]
    snaps = sorted(p for p in os.listdir(out) if p.endswith(".h5"))
    want = "%s_%06d.h5" % (name, STEPS)
    if want not in snaps:
        raise RuntimeError("%s: no snapshot %s in %s (found %s)" % (scene, want, out, snaps))
    h = hashlib.sha256()
    hash_snapshot(os.path.join(out, want), h, ignore)
    hash_energy_log(os.path.join(out, name + "_energy.csv"), h)
    return name, h.hexdigest()


def scenes(args):
    d = os.path.join(ROOT, "drivers", "scenes")
    return sorted(os.path.join(d, p) for p in os.listdir(d) if p.endswith(".yaml"))


def compute(args):
    tmp = tempfile.mkdtemp(prefix="sph_golden_")
    try:
        got = {}
        for sc in scenes(args):
            out = os.path.join(tmp, os.path.basename(sc))
            name, digest = run_scene(args.sph, sc, out, args.threads, args.ranks, args.ignore_attr)
            got[name] = digest
            print("%-40s %s" % (name, digest), flush=True)
        d = os.path.join(ROOT, "drivers", "scenes")
        for base, tag, sets in VARIANTS:
            out = os.path.join(tmp, base + "+" + tag)
            _, digest = run_scene(args.sph, os.path.join(d, base + ".yaml"), out, args.threads,
                                  args.ranks, args.ignore_attr, sets)
            got[base + "+" + tag] = digest
            print("%-40s %s" % (base + "+" + tag, digest), flush=True)
        return got
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["check", "regen"])
    ap.add_argument("--sph", required=True, help="the sph program")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--list", default=os.path.join(HERE, "hashes.txt"))
    ap.add_argument("--ignore-attr", action="append", default=[],
                    help="leave this snapshot attribute out (to show that a change of the "
                         "attribute set left every other bit alone; not for the tests)")
    args = ap.parse_args()
    got = compute(args)
    if args.mode == "regen":
        with open(args.list, "w") as f:
            f.write("# scene sha256 (tests/golden/golden.py; %d steps per scene)\n" % STEPS)
            for k in sorted(got):
                f.write("%s %s\n" % (k, got[k]))
        print("wrote", args.list)
        return 0
    want = {}
    with open(args.list) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                k, v = line.split()
                want[k] = v
    bad = []
    for k in sorted(set(want) | set(got)):
        if want.get(k) != got.get(k):
            bad.append("%s: expected %s, got %s" % (k, want.get(k), got.get(k)))
    for b in bad:
        print("MISMATCH", b)
    print("golden: %d of %d scenes match" % (len(want) - len([b for b in bad if b.split(":")[0] in want]), len(want)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
