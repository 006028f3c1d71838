#!/usr/bin/env bash
# Writes the outputs of one gearscope binary that a refactor must keep byte for
# byte (simulate, bifurcate, map, continue, stiffness, fe, fe3d as JSON/CSV/
# tables/SVG), with their wall-clock fields removed, into a folder. Compare two
# builds with
#
#   contrib/outputs.sh OLD_BINARY /tmp/before
#   contrib/outputs.sh target/release/gearscope /tmp/after
#   diff -r /tmp/before /tmp/after
#
# FE3D=1 also runs fe3d (about 30 s and 2 GB).
set -euo pipefail
bin=$(realpath "$1")
out=$2
mkdir -p "$out"
cd "$out"

# Drops the fields that hold wall-clock time or memory from JSON (they differ
# between any two runs).
strip() { jq -S 'del(.. | .seconds?, .peak_rss_mb?, .elapsed_ms?)' ; }
rm -f ./*
run() { # NAME ARGS...: stdout to NAME, stderr kept beside it
    local name=$1; shift
    "$bin" "$@" >"$name" 2>"$name.stderr" || echo "exit $?" >>"$name.stderr"
    sed -i -E 's/[0-9]+\.[0-9]+ s\b/S s/g; s/[0-9.]+ cells\/s/C cells\/s/g' "$name.stderr" "$name"
}
json() { local name=$1; shift; run "$name.raw" "$@" --format json; strip <"$name.raw" >"$name" && rm "$name.raw"; }

for p in $("$bin" presets | awk 'NR>1 && $1 !~ /^-/ {print $1}'); do
    json "simulate-$p.json" simulate --preset "$p"
done
run simulate-table.txt simulate
run simulate-poincare.csv simulate --format csv --data poincare
run simulate-trace.csv simulate --format csv --data trace
run simulate-spectrum.csv simulate --format csv --data spectrum
run simulate-svg.txt simulate --preset point-fe-0.1 --svg simulate.svg
json bifurcate-fe.json bifurcate --param operating.error_amplitude --from 0 --to 0.3 --steps 60 --direction both --svg bifurcate.svg
json bifurcate-omega.json bifurcate --preset jump-hysteresis --param dimensionless.omega --from 0.5 --to 1.5 --steps 40 --direction both
run bifurcate.csv bifurcate --param operating.backlash_mm --from 0 --to 0.8 --steps 30 --format csv
json continue-omega.json continue --preset jump-hysteresis --param dimensionless.omega --from 0.5 --to 1.5 --svg continue.svg
json continue-fe.json continue --param operating.error_amplitude --from 0.02 --to 0.12
run continue.txt continue --preset jump-hysteresis --param operating.speed_rpm --from 500 --to 1500
json map.json map --x operating.speed_rpm --x-range 500:4500:12 --y operating.error_amplitude --y-range 0:0.3:8 --svg map.svg
run map.csv map --x operating.backlash_mm --x-range 0:0.8:6 --y operating.damping_ratio --y-range 0.05:0.2:5 --format csv
for k in 0 1; do
    run map-part-$k.txt map --x operating.speed_rpm --x-range 500:4500:12 --y operating.error_amplitude --y-range 0:0.3:8 --shard $k/2 --format json --output map-part-$k.json
done
run merge.json merge map-part-0.json map-part-1.json --format json
json stiffness.json stiffness --svg stiffness.svg
run stiffness.txt stiffness
run stiffness.csv stiffness --format csv
json stiffness-spur.json stiffness --preset spur-steel-20-20
json stiffness-block.json stiffness --set mesh.tooth_model=block --set mesh.load_width=dispersed
json fe.json fe --preset spur-steel-20-20
run fe.txt fe
run presets.txt presets
run presets-keys.txt presets keys
run presets-show.toml presets show default
if [ "${FE3D:-0}" = 1 ]; then
    json fe3d.json fe3d
fi
echo "outputs of $bin in $out: $(ls | wc -l) files"
