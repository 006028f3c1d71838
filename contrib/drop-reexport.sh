#!/usr/bin/env bash
# Drops the blanket re-export of the core's modules from src/lib.rs and points
# the application at the core itself: every `gearscope::M` and `crate::M` of a
# core module M (in src/, tests/ and the docs' code) becomes `gearscope_core::M`,
# with the two old names of renamed modules (`physical` -> `model`, `budget` ->
# `step_budget`) mapped on the way. Mechanical and idempotent: run it at the
# repository's root on a tree that builds, then `cargo build` and the tests.
#
#   contrib/drop-reexport.sh          # rewrite in place
#   contrib/drop-reexport.sh --check  # list what it would change, change nothing
set -euo pipefail
cd "$(dirname "$0")/.."

# The core's public modules (core/src/lib.rs's `pub mod` lines) and the
# application's aliases of renamed ones.
mapfile -t modules < <(sed -n 's/^pub mod \([a-z_0-9]*\);$/\1/p' core/src/lib.rs)
[ ${#modules[@]} -gt 0 ] || { echo "no pub mod in core/src/lib.rs" >&2; exit 1; }
alt=$(IFS='|'; echo "${modules[*]}")
declare -A alias=([physical]=model [budget]=step_budget)

mapfile -t files < <(find src tests -name '*.rs' -type f | sort)

script=$(mktemp)
trap 'rm -f "$script"' EXIT
{
    for old in "${!alias[@]}"; do
        echo "s/\\b(gearscope|crate)::${old}\\b/gearscope_core::${alias[$old]}/g"
    done
    # `gearscope::M` anywhere; `crate::M` only where M is a core module (the
    # binary's own modules are cli and tui, whose paths start with those names).
    echo "s/\\b(gearscope|crate)::(${alt})\\b/gearscope_core::\\2/g"
} >"$script"

if [ "${1:-}" = "--check" ]; then
    for f in "${files[@]}"; do
        sed -E -f "$script" "$f" | diff -u --label "$f" --label "$f (after)" "$f" - || true
    done
    exit 0
fi

for f in "${files[@]}"; do
    [ "$f" = src/lib.rs ] && continue
    sed -E -i -f "$script" "$f"
done

# src/lib.rs: the `pub use gearscope_core::{ ... };` block of modules, the
# comment before the alias line and the alias line go; what remains is the
# application's own library modules.
python3 - <<'EOF'
import re
p = "src/lib.rs"
s = open(p).read()
s = re.sub(r"\npub use gearscope_core::\{[^}]*\};\n", "\n", s, count=1)
s = re.sub(r"(//[^\n]*\n)*pub use gearscope_core::\{[^}]* as [^}]*\};\n", "", s, count=1)
s = re.sub(
    r"//! The core's modules are re-exported here.*?binary\.\n",
    "//! The application's own library modules are `plot` (the SVG writer),\n"
    "//! `reproduce` (the source's parameter studies and their report) and\n"
    "//! `atomic_write`; the core is used as `gearscope_core` (its curated API:\n"
    "//! core/src/lib.rs). The CLI and the explorer live in the binary.\n",
    s, count=1, flags=re.S)
s = re.sub(r"\n{3,}", "\n\n", s)
open(p, "w").write(s)
EOF
if grep -q 'pub use gearscope_core' src/lib.rs; then
    echo "src/lib.rs still re-exports the core:" >&2
    grep -n 'pub use gearscope_core' src/lib.rs >&2
    exit 1
fi
echo "rewritten ${#files[@]} files; now: cargo fmt && cargo build --release && cargo test --release"
