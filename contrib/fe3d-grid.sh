#!/usr/bin/env bash
# Regenerate the cached 3-D FE tables of tests/data/fe3d/ (the fit and
# hold-out set of the effective loaded width, docs/model.md §11): one
# `gearscope fe3d --format csv` per variant preset, the source pair itself at
# 11 positions. About 15–20 s and 2 GB per variant on a 2-core machine.
# Usage: contrib/fe3d-grid.sh [path/to/gearscope]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/target/release/gearscope}"
dir="$here/tests/data/fe3d"
"$bin" fe3d --preset default --positions 11 --format csv --output "$dir/default.csv"
for preset in "$dir"/*.toml; do
    "$bin" fe3d --preset "$preset" --positions 7 --format csv --output "${preset%.toml}.csv"
done
