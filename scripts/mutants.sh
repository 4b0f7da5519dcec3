#!/usr/bin/env bash
# Mutation testing of the CPU core: cargo-mutants changes one operator, constant or return value at a time in the
# named files and reruns the library's unit tests (`cargo test --lib`); a mutant the tests still pass on is missed.
# Prints caught / missed / unviable / timeout per file and the missed mutants, and a row per file for the table in
# docs/hardening.md (date and commit; a timeout counts as caught: the tests did not pass). Not in CI: about 6-10 s a mutant on one job, a whole layer takes hours, so run
# it on the files a change touches.
#
# Usage: scripts/mutants.sh [FILE...]     files of src/motion, src/planning or src/walk; none: all of them
# Needs: cargo install cargo-mutants --locked. Output in target/mutants/mutants.out (MUTANTS_OUT to change).
# Equivalent mutants (ones no test can tell from the original) are excluded in .cargo/mutants.toml, with reasons.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v cargo-mutants >/dev/null; then
  echo "scripts/mutants.sh needs cargo-mutants: cargo install cargo-mutants --locked" >&2
  exit 2
fi
files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  mapfile -t files < <(find src/motion src/planning src/walk -name '*.rs' | sort)
fi
args=()
for f in "${files[@]}"; do
  case "$f" in
    src/motion/*.rs | src/planning/*.rs | src/walk/*.rs) ;;
    *) echo "$f: expected a .rs file under src/motion, src/planning or src/walk" >&2; exit 2 ;;
  esac
  [ -f "$f" ] || { echo "$f: no such file" >&2; exit 2; }
  args+=(--file "$f")
done
out="${MUTANTS_OUT:-target/mutants}"
mkdir -p "$out"
# One job, niced: the build of each mutant already uses every core. cargo-mutants exits non-zero when any mutant
# is missed, which is a result here, not a failure.
status=0
# Settings (no renderer, --lib) and equivalent mutants' exclusions are in .cargo/mutants.toml; MUTANTS_ARGS adds
# options (e.g. --copy-target=true to start from this tree's build).
read -r -a extra <<<"${MUTANTS_ARGS:-}"
# --in-place (mutate this tree and reuse its build: minutes instead of a fresh build) refuses --jobs.
jobs=(--jobs 1)
[[ " ${extra[*]} " == *" --in-place "* ]] && jobs=()
nice -n 19 cargo mutants "${jobs[@]}" "${args[@]}" --output "$out" "${extra[@]}" || status=$?
# 0: all caught, 2: some missed, 3: some timed out; anything else (1, 4: the baseline failed) is a failure.
case "$status" in 0 | 2 | 3) ;; *) echo "cargo mutants failed (exit $status)" >&2; exit "$status" ;; esac
results="$out/mutants.out"
count() { grep -c "^$2:" "$results/$1.txt" 2>/dev/null || true; }
commit="$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- src || echo '+changes')"
echo
printf '%-34s %7s %7s %9s %8s %8s\n' file caught missed unviable timeout score
for f in "${files[@]}"; do
  c=$(count caught "$f"); m=$(count missed "$f"); u=$(count unviable "$f"); t=$(count timeout "$f")
  viable=$((c + m + t))
  score=$([ "$viable" -gt 0 ] && echo "$(((c + t) * 100 / viable)) %" || echo "-")
  printf '%-34s %7d %7d %9d %8d %8s\n' "$f" "$c" "$m" "$u" "$t" "$score"
done
echo
echo "missed:"
grep -h . "$results/missed.txt" 2>/dev/null | sort -t: -k1,1 -k2,2n || true
echo
echo "rows for docs/hardening.md:"
for f in "${files[@]}"; do
  c=$(count caught "$f"); t=$(count timeout "$f")
  printf '| `%s` | %s | %s | %d | %d | %d |\n' "$f" "$(date -u +%F)" "$commit" $((c + t)) \
    "$(count missed "$f")" "$(count unviable "$f")"
done
