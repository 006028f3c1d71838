#!/usr/bin/env bash
# A gearscope regime map as a Slurm job array: task K of N computes the rows
# K, K+N, K+2N, … (gearscope reads SLURM_ARRAY_TASK_ID/_MIN/_COUNT) and
# writes MAP_DIR/part-K.json; run with the argument `merge` (as a job that
# depends on the array) it joins the parts into MAP_DIR/map.json and map.svg.
#
#   export GEARSCOPE=$PWD/target/release/gearscope   # or gearscope on PATH
#   export MAP_DIR=$PWD/map-500x500
#   export MAP_ARGS="--x operating.speed_rpm --x-range 500:4500:500 \
#                    --y operating.error_amplitude --y-range 0:0.2:500"
#   contrib/slurm/submit.sh 100        # 100 array tasks + the merge job
#
# or by hand:
#   jid=$(sbatch --parsable --array=0-99 contrib/slurm/map.sbatch)
#   sbatch --dependency=afterok:${jid%%;*} contrib/slurm/map.sbatch merge
#
# A task that is killed or requeued resumes from its checkpoint
# (part-K.json.partial): only its missing rows are recomputed. See docs/slurm.md.
#SBATCH --job-name=gearscope-map
#SBATCH --cpus-per-task=2
#SBATCH --time=12:00:00
#SBATCH --output=gearscope-map-%A_%a.log
#SBATCH --requeue
set -euo pipefail

GEARSCOPE=${GEARSCOPE:-gearscope}
: "${MAP_DIR:?set MAP_DIR to the directory for the parts and the map}"
: "${MAP_ARGS:?set MAP_ARGS to the arguments of gearscope map (--x … --y-range …)}"
mkdir -p "$MAP_DIR"
# rayon uses the CPUs Slurm gave the task, not the whole node.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

if [ "${1:-}" = merge ]; then
    shopt -s nullglob
    parts=("$MAP_DIR"/part-*.json)
    [ ${#parts[@]} -gt 0 ] || { echo "map.sbatch: no parts in $MAP_DIR" >&2; exit 1; }
    exec "$GEARSCOPE" merge "${parts[@]}" --format json --output "$MAP_DIR/map.json" \
        --svg "$MAP_DIR/map.svg"
fi

: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-(N-1) map.sbatch}"
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
part=$(printf '%s/part-%05d.json' "$MAP_DIR" "$k")
# MAP_ARGS is a list of words (no spaces inside one argument).
# shellcheck disable=SC2086
exec "$GEARSCOPE" map $MAP_ARGS --format json --output "$part" --resume
