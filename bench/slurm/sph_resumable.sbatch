#!/bin/bash
# A long sph run as a chain of Slurm jobs that never loses work: each job runs until it is
# done or until its time is nearly up, then resubmits itself to continue where it stopped.
#
#   sbatch bench/slurm/sph_resumable.sbatch                       # the header's defaults
#   sbatch --export=ALL,SCENE=my.yaml,OUT=runs/my bench/slurm/sph_resumable.sbatch
#   touch runs/my/stop                                            # end the chain cleanly
#
# The first job starts the run (exit 2 if OUT already holds another run of the scene: give
# OVERWRITE=1 to replace it); every later one continues from the newest snapshot that passes
# the restart check (--restart latest). sph stops on its own before --max-wall-time (the
# job's limit less MARGIN seconds), and on the SIGTERM Slurm sends SIGNAL_SECONDS before the
# limit (--signal), writing a snapshot of the step it reached. Exit codes:
#   0  the run is complete: the chain ends
#   3  stopped early, resumable: resubmit (unless the stop file stopped it: the user asked)
#   1  runtime failure (blow-up, I/O), 2 bad input: a resubmission would repeat it, so stop
# Wall-clock checkpoints (CHECKPOINT_EVERY seconds, the newest KEEP kept) bound what a node
# failure can lose.
#
#SBATCH --job-name=sph_resumable
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=sph_resumable_%j.log
#SBATCH --open-mode=append

set -uo pipefail

# ---- the build's modules (a typical Lmod/Spack site; docs/CLUSTER.md): the same as at build
# time. MODULES="" skips this.
MODULES=${MODULES-"gcc openmpi hdf5 gsl libyaml"}
if [[ -n "$MODULES" ]] && command -v module >/dev/null 2>&1; then
    # shellcheck disable=SC2086
    module load $MODULES || { echo "module load $MODULES failed" >&2; exit 1; }
fi

# ---- parameters (environment overrides) --------------------------------------------------
SPH_ROOT=${SPH_ROOT:-${SLURM_SUBMIT_DIR:-$PWD}}
SPH=${SPH:-$SPH_ROOT/build/drivers/sph}
SCENE=${SCENE:-$SPH_ROOT/drivers/scenes/dam_break_3d_large.yaml}
OUT=${OUT:-$SPH_ROOT/runs/sph_resumable}
MARGIN=${MARGIN:-180}                 # seconds of the job's limit left to sph's stop and exit
CHECKPOINT_EVERY=${CHECKPOINT_EVERY:-600}
KEEP=${KEEP:-2}
OVERWRITE=${OVERWRITE:-0}
MAX_JOBS=${MAX_JOBS:-50}              # a bound on the chain, against a run that never ends
JOB_INDEX=${JOB_INDEX:-1}

# ---- the job's wall-time limit, from Slurm (D-HH:MM:SS, HH:MM:SS, MM:SS or minutes) ------
limit_seconds() {
    local t="$1" d=0 h=0 m=0 s=0
    [[ "$t" == *-* ]] && { d=${t%%-*}; t=${t#*-}; }
    IFS=: read -r -a p <<< "$t"
    case ${#p[@]} in
        1) m=${p[0]} ;;
        2) m=${p[0]}; s=${p[1]} ;;
        3) h=${p[0]}; m=${p[1]}; s=${p[2]} ;;
    esac
    echo $(( ((10#$d * 24 + 10#$h) * 60 + 10#$m) * 60 + 10#$s ))
}
time_limit=$(squeue -h -j "${SLURM_JOB_ID:-0}" -o %l 2>/dev/null || true)
if [[ -n "$time_limit" && "$time_limit" != UNLIMITED ]]; then
    wall=$(( $(limit_seconds "$time_limit") - MARGIN ))
else
    wall=$(( 7200 - MARGIN ))
fi
(( wall > 60 )) || wall=60

export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1} OMP_PLACES=cores OMP_PROC_BIND=close

# ---- start or continue ---------------------------------------------------------------------
batch=(--out "$OUT" --max-wall-time "$wall" --checkpoint-every "$CHECKPOINT_EVERY"
       --keep-checkpoints "$KEEP")
if compgen -G "$OUT/*_[0-9][0-9][0-9][0-9][0-9][0-9]*.h5" > /dev/null; then
    args=(run --restart latest "${batch[@]}")
else
    args=(run "$SCENE" "${batch[@]}")
    [[ "$OVERWRITE" == 1 ]] && args+=(--overwrite)
fi
echo "sph_resumable: job ${SLURM_JOB_ID:-?} (${JOB_INDEX} of at most ${MAX_JOBS}): sph ${args[*]}"
log=$(mktemp)
srun --cpus-per-task="${SLURM_CPUS_PER_TASK:-1}" "$SPH" "${args[@]}" 2> >(tee "$log" >&2)
rc=$?
wait # the tee

case $rc in
    0) echo "sph_resumable: the run is complete" ;;
    3)
        if grep -q "on the stop file" "$log"; then
            echo "sph_resumable: stopped by the stop file: not resubmitting"
        elif (( JOB_INDEX >= MAX_JOBS )); then
            echo "sph_resumable: $MAX_JOBS jobs reached: not resubmitting"
        else
            echo "sph_resumable: stopped early, resubmitting"
            sbatch --export=ALL,JOB_INDEX=$((JOB_INDEX + 1)),OVERWRITE=0 "$0"
        fi ;;
    *) echo "sph_resumable: sph exited $rc (1 runtime failure, 2 bad input): stopping" ;;
esac
rm -f "$log"
exit $rc
