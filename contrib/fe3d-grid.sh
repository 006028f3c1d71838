#!/usr/bin/env bash
# Regenerate the cached 3-D FE tables of tests/data/fe3d/ (the fit and
# hold-out set of the effective loaded width, the thin rims and the wider
# grid of issue 22, docs/model.md §11): one `gearscope fe3d --format csv` per
# variant preset, the source pair itself at 11 positions. About 15 s–2 min and
# 2 GB per variant on a 2-core machine; the 100-tooth grid gears take up to
# 8 min and 5.7 GB (≈ 40 min for all at load ≈ 12). Then regenerate
# core/src/stiffness/trust.rs's GRID with `gearscope fe3d --fit-width
# --trust-table --input tests/data/fe3d`.
# Usage: contrib/fe3d-grid.sh [path/to/gearscope]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/target/release/gearscope}"
dir="$here/tests/data/fe3d"
"$bin" fe3d --preset default --positions 11 --format csv --output "$dir/default.csv"
for preset in "$dir"/*.toml; do
    "$bin" fe3d --preset "$preset" --positions 7 --format csv --output "${preset%.toml}.csv"
done
