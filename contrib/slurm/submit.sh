#!/usr/bin/env bash
# Submit a sharded gearscope map: SHARDS array tasks of map.sbatch, then the
# merge job, which starts only when every task succeeded (afterok).
#   usage: GEARSCOPE=… MAP_DIR=… MAP_ARGS="…" submit.sh SHARDS [sbatch options…]
set -euo pipefail
n=${1:?usage: submit.sh SHARDS [sbatch options...]}
shift
script="$(cd "$(dirname "$0")" && pwd)/map.sbatch"
: "${MAP_DIR:?set MAP_DIR}" "${MAP_ARGS:?set MAP_ARGS}"
mkdir -p "$MAP_DIR"
jid=$(sbatch --parsable --array=0-$((n - 1)) --output="$MAP_DIR/slurm-%A_%a.log" "$@" "$script")
jid=${jid%%;*}
mid=$(sbatch --parsable --dependency=afterok:"$jid" --cpus-per-task=1 \
    --output="$MAP_DIR/slurm-merge-%j.log" "$script" merge)
echo "array job $jid ($n shards), merge job ${mid%%;*}: $MAP_DIR/map.json when done"
