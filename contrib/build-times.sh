#!/usr/bin/env bash
# Build cost of two revisions side by side, on this machine: for each of REV_A
# and REV_B, a fresh clone at that revision with its own CARGO_TARGET_DIR, then
#
#   build  clean `cargo build --release`
#   norun  clean `cargo test --release --no-run`
#   suite  `cargo test --release` on that build, without the fuzz suite (the
#          tmux and Slurm suites are #[ignore]d and do not run)
#   size   the release binary, bytes
#
# interleaved A B A B ... (RUNS rounds) so that a change of the machine's load
# hits both alike; prints each run, then the medians and the ratio B/A, with
# the machine (nproc, load average before and after each step). Times are wall
# seconds and CPU seconds (user + sys of cargo and everything it ran).
#
#   contrib/build-times.sh REV_A REV_B            # 2 rounds, all steps
#   RUNS=3 contrib/build-times.sh main HEAD
#   STEPS="build" PACKAGE=gearscope-core RUNS=1 contrib/build-times.sh A B   # small scale
#
# PACKAGE limits every cargo command to one crate of the workspace (-p);
# STEPS is a subset of "build norun suite"; WORK is where the clones and target
# folders go (default: a new temporary folder, removed at the end); CARGO_FLAGS
# are added to every cargo command (default --offline: the registry cache
# serves both revisions). The last lines are a table for docs/performance.md.
set -euo pipefail

[ $# -eq 2 ] || { sed -n '2,24p' "$0" >&2; exit 2; }
repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
runs=${RUNS:-2}
steps=${STEPS:-build norun suite}
cargo_flags=${CARGO_FLAGS:---offline}
pkg=()
[ -n "${PACKAGE:-}" ] && pkg=(-p "$PACKAGE")
for s in $steps; do
    case $s in build|norun|suite) ;; *) echo "unknown step $s" >&2; exit 2 ;; esac
done
case $runs in ''|*[!0-9]*|0) echo "RUNS must be a positive integer" >&2; exit 2 ;; esac

keep_work=${WORK:+1}
work=${WORK:-$(mktemp -d "${TMPDIR:-/tmp}/build-times.XXXXXX")}
mkdir -p "$work"
[ -n "$keep_work" ] || trap 'rm -rf "$work"' EXIT
results=$work/results.tsv
: >"$results"

declare -A sha
for side in A B; do
    rev=$1; [ "$side" = B ] && rev=$2
    sha[$side]=$(git -C "$repo" rev-parse --verify --quiet "$rev^{commit}") \
        || { echo "not a revision: $rev" >&2; exit 2; }
    rm -rf "$work/$side"
    git clone --quiet --no-checkout "$repo" "$work/$side"
    git -C "$work/$side" checkout --quiet --detach "${sha[$side]}"
done

load() { cut -d' ' -f1-3 /proc/loadavg; }

# SIDE STEP ROUND: one measurement, appended to $results as
# side step round wall cpu load_before load_after
measure() {
    local side=$1 step=$2 round=$3 dir=$work/$1 target=$work/target-$1
    local before after tfile=$work/time
    local -a cmd
    # shellcheck disable=SC2206 # CARGO_FLAGS is a list of words
    local -a flags=($cargo_flags)
    case $step in
        build) rm -rf "$target"; cmd=(cargo build --release "${flags[@]}" "${pkg[@]}") ;;
        norun) rm -rf "$target"; cmd=(cargo test --release "${flags[@]}" "${pkg[@]}" --no-run) ;;
        suite) cmd=(cargo test --release "${flags[@]}" "${pkg[@]}" -- --skip fuzz) ;;
    esac
    before=$(load)
    (cd "$dir" && CARGO_TARGET_DIR=$target /usr/bin/time -o "$tfile" -f '%e %U %S' \
        "${cmd[@]}" >"$work/log-$side-$step-$round" 2>&1) \
        || { echo "failed: ${cmd[*]} at ${sha[$side]} (log $work/log-$side-$step-$round)" >&2
             tail -n 20 "$work/log-$side-$step-$round" >&2; exit 1; }
    after=$(load)
    read -r wall user sys <"$tfile"
    local cpu
    cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.1f", u + s }')
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$side" "$step" "$round" "$wall" "$cpu" \
        "$before" "$after" >>"$results"
    printf '%s %-5s round %s  %8.1f s wall  %8.1f s CPU  load %s -> %s\n' \
        "$side" "$step" "$round" "$wall" "$cpu" "$before" "$after"
}

echo "machine: $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GB", $2/1048576}' /proc/meminfo), load average $(load)"
echo "A = ${sha[A]:0:12} ($1), B = ${sha[B]:0:12} ($2); $runs round(s) A B; steps: $steps${PACKAGE:+; package $PACKAGE}"
declare -A size
for round in $(seq "$runs"); do
    for side in A B; do
        # "suite" runs on the build of "norun"; without "norun" it builds first
        # (that build is not reported).
        for step in $steps; do measure "$side" "$step" "$round"; done
        bin=$work/target-$side/release/gearscope
        [ -f "$bin" ] && size[$side]=$(stat -c %s "$bin")
    done
done

median() { # SIDE STEP COLUMN(4 wall, 5 cpu)
    awk -F'\t' -v s="$1" -v t="$2" -v c="$3" '$1 == s && $2 == t { print $c }' "$results" \
        | sort -g | awk '{ v[NR] = $1 } END {
            if (NR == 0) { print "-"; exit }
            m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
            printf "%.1f", m }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a > 0 && b != "-") printf "%.2f", b / a; else print "-" }'; }

echo
echo "| median of $runs | A ${sha[A]:0:7} wall (CPU) | B ${sha[B]:0:7} wall (CPU) | B/A wall (CPU) |"
echo "|---|---|---|---|"
for step in $steps; do
    aw=$(median A "$step" 4); ac=$(median A "$step" 5)
    bw=$(median B "$step" 4); bc=$(median B "$step" 5)
    case $step in
        build) name="clean \`cargo build --release\`" ;;
        norun) name="clean \`cargo test --release --no-run\`" ;;
        suite) name="\`cargo test --release\` run, without fuzz" ;;
    esac
    echo "| $name | $aw s ($ac s) | $bw s ($bc s) | $(ratio "$aw" "$bw") ($(ratio "$ac" "$bc")) |"
done
if [ -n "${size[A]:-}" ] && [ -n "${size[B]:-}" ]; then
    echo "| release binary | ${size[A]} B | ${size[B]} B | $(ratio "${size[A]}" "${size[B]}") |"
fi
echo "machine: $(nproc) cores, load average at the end $(load)"
