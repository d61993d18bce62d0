#!/usr/bin/env bash
# Fuzzes the scene loader with libFuzzer for a fixed time budget (fuzz/README.md).
# Usage: scripts/fuzz.sh [SECONDS]   (default 300)
#
# Configures and builds the `fuzz` preset (clang, ASan + UBSan, build/fuzz), copies the seed scenes
# (scenes/, tests/scenes/, tests/bad_scenes/, and the past findings fuzz/regressions/, which are
# replayed first) into the working corpus build/fuzz/corpus (kept and
# grown between runs, not committed), runs fuzz_scene_loader with the scene dictionary and prints a
# summary. Findings (crash-*, leak-*, timeout-*, oom-*) go to build/fuzz/artifacts/; the exit code
# is 1 if this run found one, 0 otherwise. The full libFuzzer log is build/fuzz/fuzz.log.
set -euo pipefail
cd "$(dirname "$0")/.."

budget="${1:-300}"
if ! [[ "$budget" =~ ^[0-9]+$ ]] || [ "$budget" -lt 1 ]; then
  echo "usage: scripts/fuzz.sh [SECONDS]   (a whole number of seconds >= 1, default 300)" >&2
  exit 2
fi

build=build/fuzz
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
fuzzer="$build/fuzz/fuzz_scene_loader"

corpus="$build/corpus"
artifacts="$build/artifacts"
log="$build/fuzz.log"
mkdir -p "$corpus" "$artifacts"
# The inputs of past findings (fuzz/regressions/) must pass before anything new is tried.
shopt -s nullglob
regressions=(fuzz/regressions/*.json)
if [ "${#regressions[@]}" -gt 0 ]; then
  if ! "$fuzzer" "${regressions[@]}" >"$build/regressions.log" 2>&1; then
    echo "a past finding is back: see $build/regressions.log" >&2
    grep -E '^(Running:|==[0-9]+==ERROR|SUMMARY:|fuzz_scene_loader:|.*runtime error:)' "$build/regressions.log" | tail -n 5 >&2
    exit 1
  fi
  echo "fuzz/regressions: ${#regressions[@]} past findings pass"
fi

# Seeds, prefixed by their folder (scenes/box3d.json and tests/scenes/box3d.json differ).
for dir in scenes tests/scenes tests/bad_scenes fuzz/regressions; do
  prefix="seed_$(echo "$dir" | tr '/' '_')_"
  for f in "$dir"/*.json; do cp "$f" "$corpus/$prefix$(basename "$f")"; done
done

stamp="$build/.fuzz_started"
touch "$stamp"
echo "fuzzing the scene loader for $budget s (log: $log, corpus: $corpus, artifacts: $artifacts/)"
status=0
UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}" \
  "$fuzzer" -max_total_time="$budget" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -dict=fuzz/scene.dict -artifact_prefix="$artifacts/" -print_final_stats=1 \
  "$corpus" >"$log" 2>&1 || status=$?

# libFuzzer adds a file for every new or reduced input and removes none: keep only the inputs that
# still add coverage (-merge=1), so the next run does not spend its budget reloading redundant ones.
if [ "$status" -eq 0 ]; then
  rm -rf "$corpus.merged" && mkdir -p "$corpus.merged"
  if "$fuzzer" -merge=1 -max_len=8192 -timeout=10 -rss_limit_mb=2048 "$corpus.merged" "$corpus" >"$build/merge.log" 2>&1; then
    rm -rf "$corpus" && mv "$corpus.merged" "$corpus"
  else
    rm -rf "$corpus.merged"
    echo "corpus merge failed (see $build/merge.log); the corpus is left as it is" >&2
  fi
fi

# ---- summary ----------------------------------------------------------------------------------
echo
echo "== fuzz_scene_loader summary =="
done_line=$(grep -E '^Done [0-9]+ runs in [0-9]+ second' "$log" | tail -n 1 || true)
last_status=$(grep -E '^#[0-9]+[[:space:]]' "$log" | tail -n 1 || true)
if [ -n "$done_line" ]; then
  echo "libFuzzer:  $done_line"
else
  runs=$(grep -E '^stat::number_of_executed_units:' "$log" | awk '{print $2}' | tail -n 1 || true)
  echo "libFuzzer:  stopped early (exit code $status)${runs:+ after $runs runs}"
fi
[ -n "$last_status" ] && echo "last state: $last_status"
for stat in number_of_executed_units average_exec_per_sec new_units_added peak_rss_mb; do
  value=$(grep -E "^stat::$stat:" "$log" | awk '{print $2}' | tail -n 1 || true)
  [ -n "$value" ] && printf '  %-26s %s\n' "$stat" "$value"
done
echo "corpus:     $(find "$corpus" -type f | wc -l) inputs in $corpus"

mapfile -t found < <(find "$artifacts" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
  -o -name 'oom-*' -o -name 'slow-unit-*' \) -newer "$stamp" | sort)
if [ "${#found[@]}" -eq 0 ] && [ "$status" -eq 0 ]; then
  echo "findings:   none"
  exit 0
fi
echo "findings:   ${#found[@]} (libFuzzer exit code $status)"
for f in "${found[@]}"; do echo "  $f   (reproduce: $fuzzer $f)"; done
grep -E '^(==[0-9]+==ERROR|SUMMARY:|fuzz_scene_loader:|.*runtime error:)' "$log" | head -n 5 | sed 's/^/  /' || true
exit 1
