#!/usr/bin/env python3
"""Batch-job lifecycle tests with real processes: stopping on a signal or the stop file,
the wall-time limit, checkpoints, --restart latest, the used-directory guard.

    lifecycle.py CASE SPH SOURCE_DIR WORK_DIR

Every case exits non-zero with a message on failure. No assertion depends on timing: a
signal is sent once the run's energy log shows it stepping, and the run is long enough that
it cannot end first (2000 steps of the 2D dam break against a few milliseconds); the
wall-time case asserts "exit 3, and the process ended before the limit plus a wide margin".
Uses Debian's python3 with h5py (tests/golden does too).
"""
import csv
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import h5py

CASE, SPH, SRC, WORK = sys.argv[1:5]
SCENE = os.path.join(SRC, "drivers", "scenes", "dam_break_2d.yaml")
NAME = "dam_break_2d"
# Long in steps, short in seconds (about 1 ms a step): a signal always lands mid-run.
LONG = ["--set", "run.end_time=100", "--set", "run.max_steps=2000", "--set", "output.interval=0"]
ENV = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive")
MPIEXEC = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none"]
STOP_LINE = re.compile(r"^sph: stopped at step (\d+) \(t = \S+ s\) (.+); snapshot (\S+); "
                       r"continue with: (.*)$", re.M)


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def sph(args, **kw):
    """Run sph to the end; (rc, combined output)."""
    r = subprocess.run([SPH, "run"] + args, env=kw.get("env", ENV), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=600)
    return r.returncode, r.stdout


def start(cmd, log):
    return subprocess.Popen(cmd, env=ENV, stdout=log, stderr=subprocess.STDOUT)


def log_lines(d):
    p = os.path.join(d, NAME + "_energy.csv")
    try:
        with open(p) as f:
            return f.read().count("\n")
    except OSError:
        return 0


def wait_stepping(proc, d, lines=6):
    """Until the energy log has a few steps (header + step 0 + some), or the process ended."""
    t0 = time.time()
    while log_lines(d) < lines and proc.poll() is None:
        if time.time() - t0 > 300:
            fail("the run in %s never started stepping" % d)
        time.sleep(0.002)


def finish(proc, log_path):
    rc = proc.wait(timeout=600)
    with open(log_path) as f:
        return rc, f.read()


def snapshots(d):
    return sorted(p for p in os.listdir(d) if re.fullmatch(NAME + r"_\d{6}\.h5", p))


def step_of(path):
    with h5py.File(path, "r") as f:
        return int(f.attrs["step"])


def check_whole(d, last_step=None):
    """The energy log, the XDMF and every snapshot are whole and agree."""
    with open(os.path.join(d, NAME + "_energy.csv")) as f:
        text = f.read()
    if not text.endswith("\n"):
        fail("%s: the energy log ends in a torn line" % d)
    rows = list(csv.reader(text.splitlines()))
    width = len(rows[0])
    for i, r in enumerate(rows):
        if len(r) != width:
            fail("%s: energy log line %d has %d fields, not %d" % (d, i + 1, len(r), width))
    steps = [int(r[0]) for r in rows[1:]]
    if steps != list(range(steps[0], steps[0] + len(steps))):
        fail("%s: energy log steps are not consecutive" % d)
    if last_step is not None and steps[-1] != last_step:
        fail("%s: energy log ends at step %d, not %d" % (d, steps[-1], last_step))
    root = ET.parse(os.path.join(d, NAME + ".xdmf")).getroot()  # raises if torn
    grids = root.findall("./Domain/Grid/Grid")
    files = set()
    for g in grids:
        for item in g.iter("DataItem"):
            files.add(item.text.split(":")[0])
    for fn in files:
        if not os.path.exists(os.path.join(d, fn)):
            fail("%s: the XDMF names %s, which is not there" % (d, fn))
    for s in snapshots(d):
        with h5py.File(os.path.join(d, s), "r") as f:
            f["particles/position"][...]
    if last_step is not None and grids[-1].get("Name") != "%s_%06d" % (NAME, last_step):
        fail("%s: the XDMF's last grid is %s, not step %d" % (d, grids[-1].get("Name"), last_step))
    return set(f for f in files if f != NAME + "_solids.h5")  # the snapshots it names


def same_run(a, b, skip=("wall_seconds",)):
    """The final snapshots are equal bit for bit (h5diff) and the energy logs line by line."""
    last = "%s_%06d.h5" % (NAME, 2000)
    r = subprocess.run(["h5diff", os.path.join(a, last), os.path.join(b, last)],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        fail("%s and %s differ:\n%s" % (a, b, r.stdout[:2000]))

    def load(d):
        with open(os.path.join(d, NAME + "_energy.csv")) as f:
            return [{k: v for k, v in row.items() if k not in skip} for row in csv.DictReader(f)]
    if load(a) != load(b):
        fail("the energy logs of %s and %s differ" % (a, b))


def stop_line(out, why):
    lines = STOP_LINE.findall(out)
    if len(lines) != 1:
        fail("expected one stop line, got %d in:\n%s" % (len(lines), out))
    step, reason, snap, cont = lines[0]
    if why not in reason:
        fail("the stop line says %r, expected %r" % (reason, why))
    if not cont.startswith(("sph run --restart latest", "mpiexec -n")):
        fail("the stop line's continue command is %r" % cont)
    return int(step), snap


def interrupted(tag, send, mpi=0):
    """A long run stopped by send(proc, dir) mid-run: exit 3, one line, a whole snapshot of
    the step reached; its --restart latest ends bit-identical to an uninterrupted run."""
    d, ref = os.path.join(WORK, tag), os.path.join(WORK, tag + "_ref")
    cmd = [SPH, "run", SCENE] + LONG + ["--quiet", "--out", d]
    if mpi:
        cmd = MPIEXEC + ["-n", str(mpi)] + cmd
    logp = os.path.join(WORK, tag + ".log")
    with open(logp, "w") as log:
        p = start(cmd, log)
        wait_stepping(p, d)
        why = send(p, d)
        rc, out = finish(p, logp)
    if rc != 3:
        fail("%s: exit %d, expected 3:\n%s" % (tag, rc, out))
    step, snap = stop_line(out, why)
    if not 0 < step < 2000:
        fail("%s: stopped at step %d" % (tag, step))
    if not os.path.exists(snap) or step_of(snap) != step:
        fail("%s: no snapshot of step %d at %s" % (tag, step, snap))
    check_whole(d, step)
    if os.path.exists(os.path.join(d, "stop")):
        fail("%s: the stop file was left behind" % tag)
    rest = ["--restart", "latest", "--quiet", "--out", d]
    r = subprocess.run((MPIEXEC + ["-n", str(mpi)] if mpi else []) + [SPH, "run"] + rest,
                       env=ENV, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=600)
    if r.returncode != 0:
        fail("%s: the restart exited %d:\n%s" % (tag, r.returncode, r.stdout))
    rc, out = sph([SCENE] + LONG + ["--quiet", "--out", ref])
    if rc != 0:
        fail("reference run exited %d:\n%s" % (rc, out))
    check_whole(d, 2000)
    same_run(d, ref, ("wall_seconds", "ranks", "imbalance") if mpi else ("wall_seconds",))
    print("%s: stopped at step %d, restart bit-identical" % (tag, step))


def by_signal(sig, name):
    def send(p, d):
        p.send_signal(sig)
        return "on " + name
    return send


def stop_file(p, d):
    open(os.path.join(d, "stop"), "w").close()
    return "on the stop file"


def case_second_signal():
    """SIGINT then SIGTERM, both pending while the process is held (SIGSTOP), so the second
    arrives while the first stop is in progress: the process dies at once on SIGTERM, and
    what is on disk is whole and restartable."""
    d, ref = os.path.join(WORK, "twice"), os.path.join(WORK, "twice_ref")
    logp = os.path.join(WORK, "twice.log")
    with open(logp, "w") as log:
        p = start([SPH, "run", SCENE] + LONG + ["--quiet", "--out", d], log)
        wait_stepping(p, d)
        p.send_signal(signal.SIGSTOP)
        p.send_signal(signal.SIGINT)
        p.send_signal(signal.SIGTERM)
        p.send_signal(signal.SIGCONT)
        rc, out = finish(p, logp)
    if rc != -signal.SIGTERM:
        fail("second signal: exit %d, expected death by SIGTERM:\n%s" % (rc, out))
    if STOP_LINE.search(out):
        fail("second signal: a stop line was printed:\n%s" % out)
    check_whole(d)
    rc, out = sph(["--restart", "latest", "--quiet", "--out", d])
    if rc != 0:
        fail("restart after the second signal exited %d:\n%s" % (rc, out))
    rc, out = sph([SCENE] + LONG + ["--quiet", "--out", ref])
    check_whole(d, 2000)
    same_run(d, ref)
    print("second signal: killed at once, files whole, restart bit-identical")


def case_mpi_one_rank():
    """Under mpiexec -n 2, SIGTERM to rank 1 alone: both ranks stop at the same step."""
    def send(p, d):
        ranks = []
        t0 = time.time()
        while len(ranks) < 2 and time.time() - t0 < 60:
            r = subprocess.run(["pgrep", "-P", str(p.pid), "-x", "sph"], stdout=subprocess.PIPE,
                               text=True)
            ranks = [int(x) for x in r.stdout.split()]
            time.sleep(0.01)
        if len(ranks) != 2:
            fail("mpi: found the ranks %s under mpiexec %d" % (ranks, p.pid))
        rank1 = [q for q in ranks
                 if "OMPI_COMM_WORLD_RANK=1\0" in open("/proc/%d/environ" % q).read()]
        os.kill(rank1[0] if rank1 else ranks[-1], signal.SIGTERM)
        return "on SIGTERM"
    interrupted("mpi", send, mpi=2)


def case_max_wall_time():
    """A 3D scene whose steps take measurable time, with a 5 s limit: exit 3 with a snapshot,
    the process gone before the limit (plus a margin no noisy machine reaches)."""
    d = os.path.join(WORK, "wall")
    t0 = time.time()
    rc, out = sph(["--set", "run.max_steps=100000", "--set", "run.end_time=1000",
                   "--set", "output.interval=0", "--max-wall-time", "00:00:05", "--out", d,
                   "--quiet"])
    elapsed = time.time() - t0
    if rc != 3:
        fail("max-wall-time: exit %d, expected 3:\n%s" % (rc, out))
    step, snap = stop_line(out, "before the wall-time limit of 5 s (")
    if elapsed > 5 + 30:
        fail("max-wall-time: the process took %.1f s against a 5 s limit" % elapsed)
    if step_of(snap) != step:
        fail("max-wall-time: the snapshot is not of step %d" % step)
    print("max-wall-time: stopped at step %d after %.1f s (limit 5 s)" % (step, elapsed))


def is_checkpoint(path):
    with h5py.File(path, "r") as f:
        return int(f.attrs.get("checkpoint", 0)) == 1


def case_checkpoints():
    """A checkpoint interval shorter than any step gives one every step: only the newest K
    stay, on disk and in the XDMF, across a restart too; scheduled snapshots all stay."""
    d = os.path.join(WORK, "ckpt")
    common = [SCENE, "--snapshot-every", "10", "--checkpoint-every", "1e-9",
              "--keep-checkpoints", "2", "--quiet", "--out", d]
    rc, out = sph(common[:1] + ["--steps", "35"] + common[1:])
    if rc != 0:
        fail("checkpoints: exit %d:\n%s" % (rc, out))
    want = [0, 10, 20, 30, 33, 34, 35]
    got = [int(s[-9:-3]) for s in snapshots(d)]
    if got != want:
        fail("checkpoints: snapshots %s, expected %s" % (got, want))
    marked = [int(s[-9:-3]) for s in snapshots(d) if is_checkpoint(os.path.join(d, s))]
    if marked != [33, 34]:
        fail("checkpoints: marked %s, expected [33, 34]" % marked)
    if check_whole(d, 35) != set(snapshots(d)):
        fail("checkpoints: the XDMF does not list exactly the snapshots")
    rc, out = sph(["--restart", "latest", "--steps", "5", "--snapshot-every", "10",
                   "--checkpoint-every", "1e-9", "--keep-checkpoints", "2", "--quiet", "--out", d])
    if rc != 0:
        fail("checkpoints: restart exit %d:\n%s" % (rc, out))
    want = [0, 10, 20, 30, 35, 38, 39, 40]
    got = [int(s[-9:-3]) for s in snapshots(d)]
    if got != want:
        fail("checkpoints after the restart: %s, expected %s" % (got, want))
    if check_whole(d, 40) != set(snapshots(d)):
        fail("checkpoints: after the restart the XDMF does not list exactly the snapshots")
    print("checkpoints: kept exactly 2, scheduled ones all stay")


def tree(d):
    out = {}
    for p in sorted(os.listdir(d)):
        with open(os.path.join(d, p), "rb") as f:
            out[p] = (f.read(), os.stat(os.path.join(d, p)).st_mtime_ns)
    return out


def case_used_dir():
    """A fresh run into a directory holding a run of the same scene exits 2, naming the files,
    and leaves them untouched."""
    d = os.path.join(WORK, "used")
    rc, out = sph([SCENE, "--steps", "10", "--snapshot-every", "5", "--quiet", "--out", d])
    if rc != 0:
        fail("used dir: first run exit %d:\n%s" % (rc, out))
    before = tree(d)
    rc, out = sph([SCENE, "--steps", "10", "--quiet", "--out", d])
    if rc != 2:
        fail("used dir: second fresh run exit %d, expected 2:\n%s" % (rc, out))
    for name in (NAME + ".xdmf", NAME + "_000000.h5", NAME + "_energy.csv"):
        if name not in out:
            fail("used dir: the message does not name %s:\n%s" % (name, out))
    if tree(d) != before:
        fail("used dir: the refused run changed the directory")
    print("used dir: refused with exit 2, files untouched")


def case_overwrite():
    """--overwrite removes the earlier series whole and nothing else."""
    d = os.path.join(WORK, "over")
    rc, out = sph([SCENE, "--steps", "20", "--snapshot-every", "5", "--quiet", "--out", d])
    if rc != 0:
        fail("overwrite: first run exit %d:\n%s" % (rc, out))
    keep = ["notes.txt", "other_scene_000005.h5"]
    for k in keep:
        open(os.path.join(d, k), "w").write("not ours\n")
    open(os.path.join(d, NAME + "_000015.h5.tmp"), "w").write("a killed run's temporary\n")
    rc, out = sph([SCENE, "--steps", "10", "--snapshot-every", "10", "--overwrite", "--quiet",
                   "--out", d])
    if rc != 0:
        fail("overwrite: exit %d:\n%s" % (rc, out))
    got = sorted(os.listdir(d))
    want = sorted(keep + [NAME + ".xdmf", NAME + "_energy.csv", NAME + "_used.yaml",
                          NAME + "_solids.h5", NAME + "_000000.h5", NAME + "_000010.h5"])
    if got != want:
        fail("overwrite: the directory holds %s, expected %s" % (got, want))
    check_whole(d, 10)
    print("overwrite: the old series removed, other files kept")


def case_restart_corrupt():
    """--restart latest skips a truncated newest snapshot with one warning naming it, and
    continues from the one before; with none left it exits 2."""
    d, ref = os.path.join(WORK, "corrupt"), os.path.join(WORK, "corrupt_ref")
    rc, out = sph([SCENE, "--steps", "20", "--snapshot-every", "10", "--quiet", "--out", d])
    if rc != 0:
        fail("corrupt: first run exit %d:\n%s" % (rc, out))
    bad = os.path.join(d, NAME + "_000020.h5")
    os.truncate(bad, 1000)
    rc, out = sph(["--restart", "latest", "--steps", "5", "--snapshot-every", "5", "--quiet",
                   "--out", d])
    if rc != 0:
        fail("corrupt: restart exit %d:\n%s" % (rc, out))
    warn = [l for l in out.splitlines() if "warning" in l and NAME + "_000020.h5" in l]
    if len(warn) != 1:
        fail("corrupt: expected one warning naming the truncated file:\n%s" % out)
    rc, out = sph([SCENE, "--steps", "15", "--snapshot-every", "15", "--quiet", "--out", ref])
    r = subprocess.run(["h5diff", os.path.join(d, NAME + "_000015.h5"),
                        os.path.join(ref, NAME + "_000015.h5")], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        fail("corrupt: the run continued from step 10 differs:\n%s" % r.stdout[:2000])
    for s in snapshots(d):
        os.truncate(os.path.join(d, s), 1000)
    rc, out = sph(["--restart", "latest", "--steps", "5", "--quiet", "--out", d])
    if rc != 2:
        fail("corrupt: with every snapshot truncated the restart exited %d, not 2:\n%s" % (rc, out))
    print("restart latest: skipped the truncated file, continued bit-identically")


def case_affinity():
    """Two OpenMP threads pinned to one CPU: one warning saying how to fix it; none for one."""
    d = os.path.join(WORK, "aff")
    env = dict(ENV, OMP_NUM_THREADS="2")
    r = subprocess.run(["taskset", "-c", "0", SPH, "run", SCENE, "--steps", "1", "--quiet",
                        "--out", d], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True, timeout=600)
    warn = [l for l in r.stdout.splitlines() if "warning" in l]
    if r.returncode != 0 or len(warn) != 1 or "--bind-to none" not in warn[0]:
        fail("affinity: exit %d, expected one warning:\n%s" % (r.returncode, r.stdout))
    r = subprocess.run(["taskset", "-c", "0", SPH, "run", SCENE, "--steps", "1", "--quiet",
                        "--out", d + "1"], env=ENV, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True, timeout=600)
    if "warning" in r.stdout:
        fail("affinity: warned with one thread:\n%s" % r.stdout)
    print("affinity: warned once for 2 threads on 1 CPU")


CASES = {
    "sigterm": lambda: interrupted("sigterm", by_signal(signal.SIGTERM, "SIGTERM")),
    "sigint": lambda: interrupted("sigint", by_signal(signal.SIGINT, "SIGINT")),
    "sigusr1": lambda: interrupted("sigusr1", by_signal(signal.SIGUSR1, "SIGUSR1")),
    "stop_file": lambda: interrupted("stop_file", stop_file),
    "second_signal": case_second_signal,
    "mpi_one_rank": case_mpi_one_rank,
    "max_wall_time": case_max_wall_time,
    "checkpoints": case_checkpoints,
    "used_dir": case_used_dir,
    "overwrite": case_overwrite,
    "restart_corrupt": case_restart_corrupt,
    "affinity": case_affinity,
}

if __name__ == "__main__":
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    CASES[CASE]()
