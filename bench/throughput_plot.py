#!/usr/bin/python3
"""Chart of bench_throughput's CSV: median stage times per step for each thread count, and
particle-steps per second per core against the target.

usage: throughput_plot.py CSV PNG [--config NAME] [--roofline PNG]
  --config NAME   the configuration of the stage chart (default: the first timed one); a
                  CSV with the scheme and dim columns names them "euler graphics 3D"
  --roofline PNG  also the roofline: each pass's GFLOP/s per core against its arithmetic
                  intensity (flops per resident byte), under the measured peak (-march=native
                  and the library's flags) and the triad bandwidth roof
Needs matplotlib and numpy (Debian's /usr/bin/python3 has both)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TARGET_PSTEPS = 1.5e6


def load(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f)]
    for r in rows:
        if r.get("scheme"):
            r["config"] = "%s %s %sD" % (r["config"], r["scheme"], r["dim"])
    return rows


def roofline(rows, path):
    """The passes of every timed (config, threads) on the roofs of the first row's core."""
    timed = [r for r in rows if r["wall_s"] and r.get("peak_gflops")]
    if not timed:
        sys.stderr.write("throughput_plot.py: no roofline columns in the CSV\n")
        return 1
    first = timed[0]
    peak, base, bw = (float(first[k]) for k in ("peak_gflops", "peak_gflops_baseline",
                                                 "triad_gbs"))
    fig, ax = plt.subplots(figsize=(14, 6.5))
    ai = np.logspace(-2, 3, 200)
    ax.plot(ai, np.minimum(peak, ai * bw), "k-", lw=1.5,
            label="roof: %.1f GFLOP/s (FMA, -march=native), %.1f GB/s (triad)" % (peak, bw))
    ax.plot(ai, np.minimum(base, ai * bw), "k--", lw=1,
            label="roof with the library's flags: %.1f GFLOP/s" % base)
    markers = {"1": "o", "2": "s"}
    colours = {}
    for c in dict.fromkeys(r["config"] for r in timed):
        for t in sorted({r["threads"] for r in timed if r["config"] == c}):
            rs = [r for r in timed if r["config"] == c and r["threads"] == t]
            for pas, fill in (("force", True), ("density", False)):
                if not float(rs[0]["flops_per_%s_pair" % pas] or 0):
                    continue
                g = float(np.median([float(r["%s_gflops_per_core" % pas]) for r in rs]))
                x = float(rs[0]["%s_flops_per_byte" % pas])
                col = colours.setdefault(c, "C%d" % len(colours))
                ax.plot([x], [g], markers.get(t, "^"), color=col, ms=8,
                        mfc=col if fill else "none",
                        label="%s, %s pass, %s thr: %.2g GFLOP/s/core (%.1f %% of peak)"
                        % (c, pas, t, g, 100 * g / peak))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("arithmetic intensity: pair flops per byte of resident particle state")
    ax.set_ylabel("GFLOP/s per core (median)")
    ax.set_title("roofline of the pair passes (%s, one core; filled: force, open: density)"
                 % first["machine"])
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("chart: %s" % path)
    return 0


def main(argv):
    args = [a for a in argv[1:]]
    config = None
    roof = None
    if "--roofline" in args:
        i = args.index("--roofline")
        roof = args[i + 1]
        del args[i : i + 2]
    if "--config" in args:
        i = args.index("--config")
        config = args[i + 1]
        del args[i : i + 2]
    if len(args) != 2:
        sys.stderr.write(__doc__)
        return 2
    rows = load(args[0])
    timed = [r for r in rows if r["wall_s"]]
    if not timed:
        sys.stderr.write("throughput_plot.py: %s has no timed rows\n" % args[0])
        return 1
    configs = []
    for r in timed:
        if r["config"] not in configs:
            configs.append(r["config"])
    if config is None:
        config = configs[0]
    stages = [k[2:-2] for k in timed[0].keys() if k.startswith("t_") and k.endswith("_s")]

    def med(rs, key):
        return float(np.median([float(r[key]) for r in rs]))

    first = timed[0]
    n = int(first["n_particles"])
    steps = int(first["steps"])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [3, 2]})

    # Stage times per step, grouped by stage, one bar per thread count.
    sel = [r for r in timed if r["config"] == config]
    threads = sorted({int(r["threads"]) for r in sel})
    x = np.arange(len(stages))
    width = 0.8 / max(1, len(threads))
    for k, t in enumerate(threads):
        rs = [r for r in sel if int(r["threads"]) == t]
        ms = [1e3 * med(rs, "t_%s_s" % s) / steps for s in stages]
        wall = 1e3 * med(rs, "wall_s") / steps
        bars = ax1.bar(x + (k - (len(threads) - 1) / 2) * width, ms, width,
                       label="%d thread%s (%.1f ms/step)" % (t, "" if t == 1 else "s", wall))
        for b, v in zip(bars, ms):
            if v > 0.02 * wall:
                ax1.annotate("%.0f%%" % (100 * v / wall), (b.get_x() + b.get_width() / 2, v),
                             ha="center", va="bottom", fontsize=7)
    ax1.set_xticks(x)
    ax1.set_xticklabels(stages)
    ax1.set_ylabel("ms per step (median)")
    ax1.set_title("stage times, config %s" % config)
    ax1.legend()

    # Particle-steps per second per core, every (config, threads), repeats as a range.
    labels, meds, lo, hi = [], [], [], []
    for c in configs:
        for t in sorted({int(r["threads"]) for r in timed if r["config"] == c}):
            vals = [float(r["particle_steps_per_s_per_core"]) for r in timed
                    if r["config"] == c and int(r["threads"]) == t]
            m = float(np.median(vals))
            labels.append("%s\n%d thr" % (c, t))
            meds.append(m)
            lo.append(m - min(vals))
            hi.append(max(vals) - m)
    xs = np.arange(len(labels))
    ax2.bar(xs, meds, 0.6, yerr=[lo, hi], capsize=4, color="tab:green")
    ax2.axhline(TARGET_PSTEPS, color="tab:red", ls="--", label="target %.2g" % TARGET_PSTEPS)
    ax2.set_xticks(xs)
    ax2.set_xticklabels(labels)
    ax2.set_ylabel("particle-steps / s / core (median, min-max)")
    ax2.set_title("throughput per core")
    ax2.legend(loc="lower right")

    fig.suptitle("libsph throughput: %s, %s cores, 1 rank, N = %d, %d steps x %d repeats"
                 % (first["machine"], first["nproc"], n, steps,
                    len([r for r in sel if int(r["threads"]) == threads[0]])))
    fig.tight_layout()
    fig.savefig(args[1], dpi=120)
    print("chart: %s" % args[1])
    if roof:
        return roofline(rows, roof)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
