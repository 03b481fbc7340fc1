#!/usr/bin/env bash
# Multi-rank tests, run by ctest with real ranks through mpiexec.
#   mpi_tests.sh CASE SPH SOURCE_DIR WORK_DIR [NOMPI_SPH]
# Every case exits non-zero with a message on failure.
# Environment (for a build against another MPI, e.g. the MPICH build test):
#   SPH_MPIEXEC     the launcher and its options, split on blanks
#                   (default: mpiexec --allow-run-as-root --oversubscribe, Open MPI's)
#   SPH_MPI_RANKS   the rank counts the equivalence cases run (default: 1 2 3 4)
set -uo pipefail
case_name="$1"; sph="$2"; src="$3"; work="$4"; nompi="${5:-}"
scenes="$src/drivers/scenes"
read -r -a mpirun <<< "${SPH_MPIEXEC:-mpiexec --allow-run-as-root --oversubscribe}"
read -r -a ranks <<< "${SPH_MPI_RANKS:-1 2 3 4}"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
# hwloc without its GL component: under MPI it connects to every X display it finds (:0,
# :1, ...), and one that another test's Xvfb takes down mid-connection ends the rank.
export HWLOC_COMPONENTS=-gl
rm -rf "$work"; mkdir -p "$work"; cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }
run() { # run P OUT ARGS...: P = 0 runs without mpiexec
    local p="$1" out="$2"; shift 2
    if [ "$p" = 0 ]; then timeout 300 "$sph" run "$@" --quiet --out "$out"
    else timeout 300 "${mpirun[@]}" -n "$p" "$sph" run "$@" --quiet --out "$out"; fi
}
same_h5() { h5diff -q "$1" "$2" > /dev/null || { h5diff "$1" "$2" | head -20 >&2; fail "$1 and $2 differ"; }; }
# The energy logs agree except the columns that describe the run, not the physics.
same_log() {
    local a="$1" b="$2"
    /usr/bin/python3 - "$a" "$b" <<'PY' || fail "energy logs $1 and $2 differ"
import csv, sys
def load(p):
    with open(p) as f:
        return [{k: v for k, v in r.items() if k not in ("wall_seconds", "ranks", "imbalance")}
                for r in csv.DictReader(f)]
a, b = load(sys.argv[1]), load(sys.argv[2])
if a != b:
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            print("first difference at line", i + 2, x, y, file=sys.stderr)
            break
    sys.exit(1)
PY
}

# equivalence NAME SCENE STEPS [--set ...]: 1..4 ranks (SPH_MPI_RANKS) and a plain run give identical
# snapshots and logs (and the build without MPI too, when given).
equivalence() {
    local name="$1" scene="$2" steps="$3"; shift 3
    run 0 ref "$scene" --steps "$steps" --snapshot-every "$steps" "$@" > /dev/null || fail "plain run"
    local f; f=$(ls ref/*_$(printf %06d "$steps").h5) || fail "no snapshot"
    f=$(basename "$f"); local stem=${f%_*}
    for p in "${ranks[@]}"; do
        run "$p" "p$p" "$scene" --steps "$steps" --snapshot-every "$steps" "$@" > /dev/null || fail "$p ranks"
        same_h5 "ref/$f" "p$p/$f"
        same_log "ref/${stem}_energy.csv" "p$p/${stem}_energy.csv"
        echo "$name: $p ranks identical to one"
    done
    if [ -n "$nompi" ]; then
        sph="$nompi" run 0 nompi "$scene" --steps "$steps" --snapshot-every "$steps" "$@" > /dev/null || fail "no-MPI build run"
        same_h5 "ref/$f" "nompi/$f"
        same_log "ref/${stem}_energy.csv" "nompi/${stem}_energy.csv"
        echo "$name: the build without MPI identical"
    fi
}

case "$case_name" in
equivalence_2d)
    equivalence 2d "$scenes/dam_break_2d.yaml" 200 --set decomposition.balance_interval=7
    ;;
equivalence_3d)
    equivalence 3d "$scenes/dam_break_3d.yaml" 200 --set fluid.spacing=0.025 \
        --set decomposition.balance_interval=13
    ;;
equivalence_open)
    # An inlet on the first rank's slab and an outlet on the last's (x, the slab axis):
    # the layers let in, the particles removed and the budget columns agree for 1-4 ranks.
    equivalence open "$scenes/channel_inflow_2d.yaml" 2000 --set decomposition.axis=x \
        --set decomposition.balance_interval=50
    ;;
equivalence_motion)
    # motion: the flume's piston driven by a ramp to 2 m/s along x (the slab axis), so its
    # wall particles migrate across slab boundaries; the solid_work column agrees too.
    equivalence motion "$scenes/wave_flume_2d.yaml" 700 --set decomposition.axis=x \
        --set decomposition.balance_interval=7 --set boundary.motions.0.kind=ramp \
        --set "boundary.motions.0.velocity=[2, 0]" --set boundary.motions.0.ramp_time=0.1
    # the piston's surface at step 700 (rank 0 writes it): the same bytes for any rank count
    for p in "${ranks[@]}"; do
        cmp -s ref/wave_flume_2d_000700_solids.h5 "p$p/wave_flume_2d_000700_solids.h5" ||
            fail "the moving solids' file of $p ranks differs from one rank's"
    done
    ;;
equivalence_shapes_2d)
    # Shapes: a disc solid's wall particles (Adami) on the slab boundaries.
    equivalence shapes_2d "$scenes/cylinder_in_tank_2d.yaml" 200 --set decomposition.axis=x \
        --set decomposition.balance_interval=7
    ;;
equivalence_stl_3d)
    # Shapes: collisions with a solid read from an STL file, across slabs (the column
    # thrown at the pillar so that it reaches it within the steps).
    equivalence stl_3d "$scenes/stl_obstacle_3d.yaml" 400 --set decomposition.axis=x \
        --set decomposition.balance_interval=11 --set "fluid.blocks.0.velocity=[3,0,0]"
    ;;
equivalence_bounded)
    # The seed's integrator with the hand-on scan across ranks, XSPH and walls.
    equivalence bounded "$scenes/block_in_box.yaml" 200 --set decomposition.axis=y \
        --set decomposition.balance_interval=5
    ;;
equivalence_bounded_total)
    # energy bound: the total bound with a summed density (density passes inside the step,
    # which migrate particles, and the global searches' exact sums) and with an integrated
    # density (the per-particle solve, the hand-on across ranks).
    equivalence bounded_total "$scenes/block_in_box.yaml" 150 --set decomposition.axis=y \
        --set integrator.energy_bound=total --set decomposition.balance_interval=5
    equivalence bounded_total_wcsph "$scenes/dam_break_2d_wcsph.yaml" 100 \
        --set integrator.name=energy-bounded --set integrator.energy_bound=total \
        --set decomposition.axis=x
    ;;
equivalence_rk4_emitter)
    # A multi-stage integrator (halo exchange at every stage) and an emitter born on the
    # slab boundaries.
    equivalence rk4_emitter "$scenes/tank_fill.yaml" 300 --set integrator.name=rk4 \
        --set decomposition.axis=x --set decomposition.balance_interval=10
    ;;
equivalence_adaptive_leapfrog)
    equivalence adaptive "$scenes/pushed_block.yaml" 200 --set integrator.name=leapfrog \
        --set integrator.adaptive=true --set decomposition.axis=x
    ;;
equivalence_wcsph)
    # The weakly-compressible scheme: Adami walls (a second halo refresh of the wall
    # pressures), continuity with delta-SPH and the kick pass (a halo refresh of the
    # accelerations), wall particles on the slab boundaries.
    equivalence wcsph "$scenes/dam_break_2d_wcsph.yaml" 200 --set decomposition.axis=x \
        --set decomposition.balance_interval=7
    ;;
equivalence_shifting)
    # The renormalisation pass (a halo refresh of the density gradient), the Antuono
    # diffusion and the particle shifting with its global top speed: the dam break with a
    # free surface and Adami walls, and the periodic Taylor-Green vortex.
    in_dir() { mkdir -p "$1" && (cd "$1" && shift && "$@") || exit 1; }
    in_dir dam equivalence shifting_dam "$scenes/dam_break_2d_wcsph.yaml" 150 \
        --set decomposition.axis=x --set decomposition.balance_interval=7 \
        --set fluid.spacing=0.00286 --set scheme.diffusion=antuono --set scheme.shifting=sun2017
    in_dir tg equivalence shifting_tg "$scenes/taylor_green_2d.yaml" 100 \
        --set scheme.diffusion=antuono --set scheme.shifting=sun2017
    # the local shift speed (a maximum over the halo's velocities) and the transport
    # velocity (a halo refresh of the background-pressure acceleration, periodic images)
    in_dir dam_local equivalence shifting_local "$scenes/dam_break_2d_wcsph.yaml" 150 \
        --set decomposition.axis=x --set decomposition.balance_interval=7 \
        --set fluid.spacing=0.00286 --set scheme.shifting=sun2017 --set scheme.shifting_speed=local
    in_dir tvf equivalence tvf_tg "$scenes/taylor_green_2d.yaml" 100 \
        --set scheme.density=summation --set scheme.shifting=none --set scheme.transport_velocity=true
    ;;
equivalence_clamp)
    # The tension limit's clamp region (the equation of state's surface pass over the halo,
    # the band's halo refresh of the surface flags): the dam break clamped in the band.
    equivalence clamp_band "$scenes/dam_break_2d_wcsph.yaml" 150 --set decomposition.axis=x \
        --set decomposition.balance_interval=7 --set fluid.spacing=0.00286 \
        --set fluid.clamp_negative_pressure=true --set fluid.pressure_floor=-50 \
        --set fluid.clamp_region=band
    ;;
equivalence_periodic)
    # Periodic boundaries (and their restart across rank counts): the slab axis periodic (the last rank's halo wraps to the first,
    # two ranks are each other's neighbours on both sides), a periodic axis across the slabs
    # with Adami walls on the others, and a fully periodic 3D box (images of images).
    # (each in its own directory: the runs of one scene would share ref/ and pN/)
    in_dir() { mkdir -p "$1" && (cd "$1" && shift && "$@") || exit 1; }
    in_dir slab equivalence periodic_slab "$scenes/taylor_green_2d.yaml" 200 \
        --set decomposition.axis=x --set decomposition.balance_interval=7
    in_dir chx equivalence periodic_channel_x "$scenes/poiseuille_2d.yaml" 100 \
        --set decomposition.axis=x
    in_dir chy equivalence periodic_channel_y "$scenes/poiseuille_2d.yaml" 100 \
        --set decomposition.axis=y --set integrator.name=rk4
    cat > tg3d.yaml <<'Y'
scene: {name: tg3d, dimension: 3}
domain: {lo: [0, 0, 0], hi: [0.5, 0.5, 0.8], periodic: [x, y, z]}
fluid: {spacing: 0.05, jitter: 0.2, rest_density: 1000, initial_velocity: taylor_green,
        initial_amplitude: 1, blocks: [{lo: [0, 0, 0], hi: [0.5, 0.5, 0.8]}]}
scheme: {name: wcsph, kernel: wendland_c2, sound_speed: 10, artificial_viscosity: 0.2,
         density: summation}
kernel: {h_factor: 1.3}
physics: {gravity: [0, 0, 0]}
integrator: {name: rk4, dt: 2.0e-3}
run: {end_time: 1}
Y
    equivalence periodic_3d tg3d.yaml 40 --set decomposition.axis=z
    # A periodic run written by 2 ranks restarts on 3 and on 1 and continues exactly.
    tg="$scenes/taylor_green_2d.yaml"
    run 2 full "$tg" --steps 40 --snapshot-every 20 --set decomposition.axis=x > /dev/null || fail "2 ranks"
    run 3 r3 --restart full/taylor_green_2d_000020.h5 --steps 20 --snapshot-every 20 > /dev/null || fail "restart on 3"
    run 0 r1 --restart full/taylor_green_2d_000020.h5 --steps 20 --snapshot-every 20 > /dev/null || fail "restart on 1"
    same_h5 full/taylor_green_2d_000040.h5 r3/taylor_green_2d_000040.h5
    same_h5 full/taylor_green_2d_000040.h5 r1/taylor_green_2d_000040.h5
    echo "periodic restart: 2 ranks -> 3 ranks and -> 1 rank continue bit-identically"
    ;;
equivalence_files)
    # fluid.files: a CSV region (a jittered lattice with a velocity field) next to a block,
    # dynamic walls, the continuity density; every rank reads the file and keeps its own.
    /usr/bin/python3 - <<'PY' || fail "writing the particle file"
import math
rows = ["x,y,vx,vy"]
for j in range(14):
    for i in range(12):
        k = j * 12 + i
        x = 0.3 + (i + 0.5) * 0.02 + 0.0008 * math.sin(1.7 * k)
        y = (j + 0.5) * 0.02 + 0.0008 * math.cos(2.3 * k)
        rows.append("%.17g,%.17g,%.17g,%.17g" % (x, y, 0.3 * math.sin(x * 9), -0.1 * y))
open("pts.csv", "w").write("\n".join(rows) + "\n")
PY
    cat > files2d.yaml <<'Y'
scene: {name: files2d, dimension: 2}
domain: {lo: [0, 0], hi: [0.8, 0.5]}
fluid:
  spacing: 0.02
  rest_density: 1000
  blocks: [{lo: [0, 0], hi: [0.2, 0.3]}]
  files: [{path: pts.csv}]
scheme: {name: wcsph, sound_speed: 20, density: continuity}
boundary: {particles: dynamic}
integrator: {name: leapfrog, dt: 2.0e-4}
run: {end_time: 1}
Y
    equivalence files files2d.yaml 300 --set decomposition.axis=x --set decomposition.balance_interval=9
    ;;
equivalence_wcsph_dynamic_rk4)
    # Dynamic walls, summed density and a multi-stage integrator, in 3D with an obstacle.
    cat > column3d.yaml <<'Y'
scene: {name: column3d, dimension: 3}
domain: {lo: [0, 0, 0], hi: [0.4, 0.2, 0.3]}
walls: {open_top: true}
fluid:
  spacing: 0.025
  rest_density: 1000
  blocks: [{lo: [0, 0, 0], hi: [0.2, 0.2, 0.2]}]
scheme: {name: wcsph, density: summation, artificial_viscosity: 0.1}
boundary:
  particles: dynamic
  obstacles: [{lo: [0.3, 0.05, 0], hi: [0.35, 0.15, 0.05]}]
integrator: {name: rk4, dt: 2e-4}
run: {end_time: 1}
Y
    equivalence wcsph_dynamic_rk4 column3d.yaml 60 --set decomposition.axis=x \
        --set decomposition.balance_interval=9
    ;;
probes)
    # The probes' CSV (a point, a gauge, the force on an obstacle across a slab boundary, a
    # flow plane, MLS, Shepard and wall-face points with sensor faces and sampling windows
    # on the obstacle) is the same bytes for every rank count as for the plain run.
    cat > probes.yaml <<'Y'
scene: {name: probes, dimension: 2}
domain: {lo: [0, 0], hi: [1, 1]}
walls: {open_top: true}
fluid: {spacing: 0.02, rest_density: 1000, blocks: [{lo: [0, 0], hi: [0.7, 0.6]}]}
scheme: {name: wcsph, sound_speed: 10, artificial_viscosity: 0.1}
boundary:
  particles: adami
  obstacles: [{lo: [0.4, 0.1], hi: [0.6, 0.3]}]
kernel: {h_factor: 1.5}
physics: {gravity: [0, -1]}
integrator: {dt: 5e-4}
run: {end_time: 1}
probes:
  interval: 0.005
  list:
    - {name: p, kind: point, point: [0.2, 0.3]}
    - {name: g, kind: gauge, point: [0.8, 0.01], end: [0.8, 0.99]}
    - {name: f, kind: force, obstacle: 0, point: [0.5, 0.2]}
    - {name: q, kind: flow, point: [0.75, 0.3], normal: [1, 0]}
    - {name: m, kind: point, point: [0.4, 0.05], interpolation: mls}
    - {name: s, kind: point, point: [0.6, 0.05], interpolation: shepard, sample_period: 0.005}
    - {name: w, kind: point, point: [0.4, 0.3], on_wall: true, interpolation: mls, sensor_radius: 0.02, sensor_normal: [0, 1], sample_period: 0.003}
Y
    equivalence probes probes.yaml 120 --set decomposition.axis=x --set decomposition.balance_interval=7
    for p in "${ranks[@]}"; do
        cmp ref/probes_probes.csv "p$p/probes_probes.csv" || fail "probes CSV differs for $p ranks"
        echo "probes: CSV of $p ranks identical to one"
    done
    [ "$(wc -l < ref/probes_probes.csv)" -ge 10 ] || fail "too few probe rows"
    ;;
halo)
    # Every particle's neighbour count in the density sum equals the brute-force count over
    # all particles, for 3 ranks.
    run 3 h "$scenes/dam_break_2d.yaml" --steps 60 --snapshot-every 60 --set decomposition.axis=x \
        --set 'output.fields=[density, neighbours]' > /dev/null || fail "3 ranks"
    /usr/bin/python3 - h/dam_break_2d_000060.h5 <<'PY' || fail "neighbour counts"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
x = f["particles/position"][:]
nb = f["particles/neighbours"][:]
s2 = float(f.attrs["kernel_support"]) ** 2
d = x[:, None, :] - x[None, :, :]
r2 = d[:, :, 0] * d[:, :, 0] + d[:, :, 1] * d[:, :, 1]
brute = (r2 < s2).sum(axis=1)
bad = np.nonzero(brute != nb)[0]
if len(bad):
    print("particles with wrong neighbour counts:", len(bad), "first", bad[0], nb[bad[0]], brute[bad[0]], file=sys.stderr)
    sys.exit(1)
print("halo: %d particles, neighbour counts equal to brute force (mean %.1f)" % (len(x), nb.mean()))
PY
    ;;
migration)
    # A block thrown across the domain: in one step it crosses one and then two slabs of
    # four (slab width 0.3 m, 0.4 m per step); every id survives exactly once and the state
    # equals the one-rank run's.
    cat > fast.yaml <<'Y'
scene: {name: fast, dimension: 2}
domain: {lo: [0, 0], hi: [1.2, 0.3]}
walls: {restitution: 1.0}
fluid:
  spacing: 0.02
  stiffness: 10
  rest_density: 0
  blocks:
    - {lo: [0.02, 0.02], hi: [0.12, 0.12], velocity: [40, 0]}
physics: {gravity: [0, 0]}
kernel: {h_factor: 1.5}
decomposition: {axis: x, balance_interval: 0}
integrator: {name: euler, dt: 0.01}
run: {end_time: 0.2}
checks: {step_distance: 0}  # 13 h per step on purpose
Y
    run 0 ref fast.yaml --snapshot-every 1 > /dev/null || fail "plain run"
    run 4 p4 fast.yaml --snapshot-every 1 > /dev/null || fail "4 ranks"
    for s in 000001 000002 000003 000010 000020; do same_h5 ref/fast_$s.h5 p4/fast_$s.h5; done
    /usr/bin/python3 - p4 <<'PY' || fail "ids"
import sys, glob, h5py, numpy as np
for p in sorted(glob.glob(sys.argv[1] + "/fast_[0-9][0-9][0-9][0-9][0-9][0-9].h5")):
    ids = np.sort(h5py.File(p, "r")["particles/id"][:])
    if not np.array_equal(ids, np.arange(len(ids))) or len(ids) != 25:
        print(p, "ids lost or duplicated", file=sys.stderr); sys.exit(1)
print("migration: 25 particles, every id once in every snapshot")
PY
    ;;
balance)
    # The dam break starts with all fluid at one end; after rebalancing the particle counts
    # per rank stay within 10 % of the mean.
    run 4 b "$scenes/dam_break_2d.yaml" --steps 100 --set decomposition.axis=x \
        --set decomposition.balance_interval=10 > /dev/null || fail "4 ranks"
    /usr/bin/python3 - b/dam_break_2d_energy.csv <<'PY' || fail "imbalance"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
worst = max(float(r["imbalance"]) for r in rows[1:])
print("balance: 4 ranks, max/mean particles per rank at most %.3f" % worst)
sys.exit(0 if worst <= 1.10 else 1)
PY
    ;;
restart)
    # A snapshot written by 2 ranks restarts on 3 and on 1, and both continue exactly as the
    # uninterrupted run does.
    s="$scenes/block_in_box.yaml"
    run 0 full "$s" --steps 40 --snapshot-every 20 --set decomposition.axis=y > /dev/null || fail "full"
    run 2 half "$s" --steps 20 --snapshot-every 20 --set decomposition.axis=y > /dev/null || fail "2 ranks"
    run 3 q3 --restart half/block_in_box_000020.h5 --steps 20 --snapshot-every 20 > /dev/null || fail "restart on 3"
    run 0 q1 --restart half/block_in_box_000020.h5 --steps 20 --snapshot-every 20 > /dev/null || fail "restart on 1"
    same_h5 full/block_in_box_000040.h5 q3/block_in_box_000040.h5
    same_h5 full/block_in_box_000040.h5 q1/block_in_box_000040.h5
    # Late in the run the fluid lies in a few cell layers on the floor: restarting on 4 ranks
    # leaves ranks without particles, which must still step with the others.
    run 0 late "$s" --steps 300 --snapshot-every 280 --set decomposition.axis=y > /dev/null || fail "late"
    run 4 late4 --restart late/block_in_box_000280.h5 --steps 20 --snapshot-every 20 > /dev/null || fail "restart on 4"
    same_h5 late/block_in_box_000300.h5 late4/block_in_box_000300.h5
    echo "restart: 2 ranks -> 3 ranks and -> 1 rank, and 1 -> 4 ranks with empty ranks, continue bit-identically"
    ;;
verify)
    # Every snapshot 3 ranks write together (Fletcher32 chunks, collective; the seal hashed
    # by the 3 ranks together) verifies and its seal equals craft.py's own; a restart on 3
    # ranks, each reading only its own rows, refuses a flipped file, a bad value
    # in the last rank's rows and a foreign scene, with exit 2 and one message, and restarts a
    # good file as the uninterrupted run continues.
    s="$scenes/block_in_box.yaml"
    run 3 p3 "$s" --steps 20 --snapshot-every 10 > /dev/null || fail "3 ranks"
    for f in p3/*_[0-9][0-9][0-9][0-9][0-9][0-9].h5; do # snapshots, not the solids
        out=$("$sph" info "$f" --verify) || fail "$f: sph info --verify exit $?"
        grep -q "verified: checksums and ranges OK" <<< "$out" || fail "$f does not verify"
    done
    craft() { /usr/bin/python3 "$src/tests/verify/craft.py" p3/block_in_box_000010.h5 "$1" "$2" || fail "craft $2"; }
    refused() { # refused FILE MESSAGE [SCENE]: a restart on 3 ranks exits 2 saying MESSAGE once
        local rc=0
        run 3 "out_$1" ${3:-} --restart "$1" --steps 2 > /dev/null 2> "err_$1" || rc=$?
        [ "$rc" = 2 ] || { cat "err_$1" >&2; fail "restart from $1: exit $rc, 2 expected"; }
        [ "$(grep -c -- "$2" "err_$1")" = 1 ] || { cat "err_$1" >&2; fail "restart from $1: not one '$2'"; }
    }
    craft same.h5 reseal # the seal the 3 ranks made together, recomputed independently
    cmp -s same.h5 p3/block_in_box_000010.h5 || fail "the 3-rank seal differs from craft.py's"
    craft flip.h5 flip:velocity
    refused flip.h5 "the file's digest"
    craft flipr.h5 flip_resealed:velocity
    refused flipr.h5 "dataset /particles/velocity: checksum mismatch"
    craft last.h5 mass_last_negative
    n=$(/usr/bin/python3 -c "import h5py; print(int(h5py.File('last.h5')['/'].attrs['particle_count']) - 1)")
    refused last.h5 "dataset /particles/mass: row $n holds -1"
    craft dup.h5 id_duplicate_far # rows 0 and N-1: read by different ranks
    refused dup.h5 "dataset /particles/id: rows 0 and $n both hold"
    cp p3/block_in_box_000010.h5 good.h5
    refused good.h5 "first differing key scene.name" "$scenes/dam_break_2d.yaml"
    run 3 q3 --restart p3/block_in_box_000010.h5 --steps 10 --snapshot-every 10 > /dev/null || fail "restart on 3"
    same_h5 p3/block_in_box_000020.h5 q3/block_in_box_000020.h5
    echo "verify: 3-rank snapshots verify, their seals match an independent one; 3-rank restarts refuse a flip, a bad last row, an id twice in two ranks' shares, a foreign scene"
    ;;
layout)
    # Output layouts on 2 and 3 ranks (parallel HDF5: every rank writes its rows of the
    # static file and of each float32, deflated snapshot) give the one-rank files' values
    # (h5diff of every dataset and the static file whole; the root attribute static_digest
    # is the static file's byte digest, which the MPI-IO layout of a file changes), and a
    # restart on 2 ranks from a static snapshot (reading that digest) equals the plain run.
    s="$scenes/dam_break_2d_wcsph.yaml"
    lay=(--set fluid.spacing=0.004 --set output.static_fields=true
         --set output.single_fields=[velocity] --set output.compression=deflate)
    run 0 ref "$s" --set fluid.spacing=0.004 --steps 40 --snapshot-every 20 > /dev/null || fail "plain run"
    run 0 l1 "$s" "${lay[@]}" --steps 40 --snapshot-every 20 > /dev/null || fail "1 rank"
    for p in 2 3; do
        run $p l$p "$s" "${lay[@]}" --steps 40 --snapshot-every 20 > /dev/null || fail "$p ranks"
        for k in 000000 000020 000040; do
            h5diff -q l1/dam_break_2d_wcsph_$k.h5 l$p/dam_break_2d_wcsph_$k.h5 /particles /particles ||
                fail "step $k: the datasets differ on $p ranks"
        done
        same_h5 l1/dam_break_2d_wcsph_000000_static.h5 l$p/dam_break_2d_wcsph_000000_static.h5
        cmp -s l1/dam_break_2d_wcsph.xdmf l$p/dam_break_2d_wcsph.xdmf || fail "the xdmf series differ ($p ranks)"
    done
    grep -q '_static.h5:/particles/mass' l3/dam_break_2d_wcsph.xdmf || fail "no static mass in the series"
    # float32 velocity: no restart point, on any rank count
    run 2 rf --restart l3/dam_break_2d_wcsph_000020.h5 --steps 20 > rf.log 2>&1 &&
        fail "a restart from a float32 snapshot was accepted"
    grep -q "velocity is float32" rf.log || fail "the float32 refusal does not name the dataset"
    run 3 s3 "$s" --set fluid.spacing=0.004 --set output.static_fields=true --steps 20 \
        --snapshot-every 20 > /dev/null || fail "static fields on 3 ranks"
    run 2 r2 --restart s3/dam_break_2d_wcsph_000020.h5 --steps 20 --snapshot-every 20 \
        --set output.static_fields=false > /dev/null || fail "restart on 2"
    same_h5 ref/dam_break_2d_wcsph_000040.h5 r2/dam_break_2d_wcsph_000040.h5
    ;;
parallel_snapshot)
    # Snapshots written collectively by 3 ranks (parallel HDF5, one hyperslab a rank) equal
    # the plain run's, hold every particle in the global shape, and restart on 2 ranks.
    # ldd's output captured first: grep -q reading ldd through a pipe, under pipefail, fails
    # when grep exits at the first match while ldd is still writing (SIGPIPE).
    libs=$(ldd "$sph") || fail "ldd $sph"
    grep -q libhdf5_openmpi <<< "$libs" || fail "$sph is not linked with the Open MPI build of HDF5"
    s="$scenes/dam_break_2d.yaml"
    run 0 ref "$s" --steps 50 --snapshot-every 25 > /dev/null || fail "plain run"
    run 3 p3 "$s" --steps 50 --snapshot-every 25 > /dev/null || fail "3 ranks"
    for k in 000000 000025 000050; do
        same_h5 ref/dam_break_2d_$k.h5 p3/dam_break_2d_$k.h5
        [ ! -e p3/dam_break_2d_$k.h5.tmp ] || fail "p3/dam_break_2d_$k.h5.tmp left behind"
    done
    cmp -s ref/dam_break_2d.xdmf p3/dam_break_2d.xdmf || fail "the xdmf series differ"
    /usr/bin/python3 - ref/dam_break_2d_000050.h5 p3/dam_break_2d_000050.h5 <<'PY' || fail "shapes"
import sys, h5py
ref, p3 = (h5py.File(p, "r") for p in sys.argv[1:])
n = int(ref.attrs["particle_count"])
if n < 100 or int(p3.attrs["particle_count"]) != n:
    print("particle_count", n, int(p3.attrs["particle_count"]), file=sys.stderr); sys.exit(1)
for name, ds in ref["particles"].items():
    got = p3["particles"][name]
    if got.shape != ds.shape or got.dtype != ds.dtype or ds.shape[0] != n:
        print(name, ds.shape, got.shape, file=sys.stderr); sys.exit(1)
if p3["particles/position"].shape != (n, 2) or list(p3["particles/index"][:]) != list(range(n)):
    print("position or index not global", file=sys.stderr); sys.exit(1)
print("parallel_snapshot: %d particles, /particles/position %s" % (n, p3["particles/position"].shape))
PY
    run 2 q2 --restart p3/dam_break_2d_000025.h5 --steps 25 --snapshot-every 25 > /dev/null || fail "restart on 2"
    same_h5 ref/dam_break_2d_000050.h5 q2/dam_break_2d_000050.h5
    echo "parallel_snapshot: 3 ranks write the plain run's snapshots; restart 3 -> 2 ranks identical"
    ;;
failure)
    # Only the last rank's block flies out of the domain: every rank must stop with exit 1
    # and the same message (printed once, by rank 0), within the time bound.
    cat > flyaway.yaml <<'Y'
scene: {name: flyaway, dimension: 2}
domain: {lo: [0, 0], hi: [1.2, 0.3]}
walls: {box: false}
physics: {gravity: [0, 0]}
fluid:
  spacing: 0.02
  blocks:
    - {lo: [0.05, 0.05], hi: [0.25, 0.15]}
    - {lo: [0.95, 0.05], hi: [1.15, 0.15], velocity: [0, 20]}
decomposition: {axis: x, balance_interval: 0}
integrator: {name: euler, dt: 0.001}
run: {end_time: 1}
Y
    start=$(date +%s)
    out=$(timeout 120 "${mpirun[@]}" -n 3 "$sph" run flyaway.yaml --quiet --out d 2>&1); rc=$?
    took=$(( $(date +%s) - start ))
    [ "$rc" = 1 ] || fail "exit code $rc, want 1: $out"
    [ "$took" -lt 100 ] || fail "took $took s"
    n=$(printf '%s\n' "$out" | grep -c "check domain")
    [ "$n" = 1 ] || fail "want the message once (printed by rank 0), got $n: $out"
    ref=$(timeout 120 "$sph" run flyaway.yaml --quiet --out d1 2>&1)
    [ "$(printf '%s\n' "$ref" | grep 'check domain')" = "$(printf '%s\n' "$out" | grep 'check domain')" ] ||
        fail "the 3-rank message differs from the one-rank message: $out / $ref"
    echo "failure: 3 ranks stopped with exit 1 in $took s, the one-rank message: $(printf '%s\n' "$out" | grep 'check domain')"
    ;;
memory)
    # A scene that needs more memory than this node has: on 3 ranks (all on this node, so the
    # node holds the whole run) every rank refuses it with the same key, within the time
    # bound, and the message gives the ranks and the ranks a node holds.
    start=$(date +%s)
    out=$(timeout 120 "${mpirun[@]}" -n 3 "$sph" check "$src/tests/bad_scenes/bad_memory.yaml" 2>&1); rc=$?
    took=$(( $(date +%s) - start ))
    [ "$rc" != 0 ] || fail "accepted: $out"
    [ "$rc" != 124 ] || fail "hung: $out"
    [ "$took" -lt 100 ] || fail "took $took s"
    n=$(printf '%s\n' "$out" | grep -c "key 'fluid.spacing': the run needs at least .* GB a node (.* over 3 ranks, 3 on a node)")
    [ "$n" -ge 1 ] || fail "want the per-node message: $out"
    echo "memory: 3 ranks refused in $took s: $(printf '%s\n' "$out" | grep -m1 'a node')"
    ;;
disk_full)
    # A disk that fills under a 3-rank parallel write: exit 1 with the system's message, no
    # signal and no hang (no rank left in a collective call another rank gave up), no
    # temporary left, every snapshot on the disk whole and sealed, the energy log's last line
    # whole. Needs root to mount the 2 MB tmpfs; skipped (77) otherwise.
    mkdir -p disk
    mount -t tmpfs -o size=2m tmpfs disk 2> /dev/null || { echo "cannot mount a tmpfs here (needs root)"; exit 77; }
    trap 'umount "$work/disk"' EXIT
    rc=0
    out=$(run 3 disk/o "$scenes/dam_break_2d.yaml" --snapshot-every 1 --steps 100 2>&1) || rc=$?
    [ "$rc" = 1 ] || fail "exit $rc, 1 expected: $out"
    grep -q "No space left on device" <<< "$out" || fail "no disk message: $out"
    if grep -q -i -E "signal|segmentation|core dumped" <<< "$out"; then fail "a rank crashed: $out"; fi
    n=0
    for f in disk/o/*_[0-9][0-9][0-9][0-9][0-9][0-9].h5; do # snapshots, not the solids
        "$sph" info --verify "$f" > /dev/null || fail "$f does not verify"
        n=$((n + 1))
    done
    [ "$n" -ge 1 ] || fail "no snapshot written before the disk filled"
    if ls disk/o/*.tmp > /dev/null 2>&1; then fail "a temporary is left: $(ls disk/o)"; fi
    [ "$(tail -c 1 disk/o/dam_break_2d_energy.csv | od -An -c | tr -d ' ')" = '\n' ] || fail "torn energy log"
    echo "disk_full: 3 ranks stopped with exit 1 ($(grep -m1 -o 'No space left on device.*' <<< "$out")); $n snapshots verify"
    ;;
*) fail "unknown case $case_name" ;;
esac
