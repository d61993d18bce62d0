#!/bin/bash
# A run stopped or killed and continued with --restart ends bit-identical to the uninterrupted run
# (docs/scenes.md, "Checkpoint and restart"): the same files, every one byte for byte but run.h5, whose
# datasets and attributes h5diff compares (compare_outputs.cmake).
#   restart_test.sh FRACVIZ SCENE OUT H5DIFF EVERY MODE [fracviz args...]
# EVERY: --checkpoint-every; MODE: until:T (stop with --until T, then restart) or kill (SIGKILL the
# run once it has written a checkpoint, then restart from that checkpoint).
set -u
fracviz=$1 scene=$2 out=$(realpath -m "$3") h5diff=$4 every=$5 mode=$6
shift 6
fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$out"
mkdir -p "$out"
"$fracviz" "$scene" -o "$out/whole" -q --no-figures --checkpoint-every "$every" "$@" || fail "the uninterrupted run failed"
[ -e "$out/whole/checkpoint.h5" ] && fail "a complete run left its checkpoint behind"

case $mode in
  until:*)
    until=${mode#until:}
    "$fracviz" "$scene" -o "$out/pieces" -q --no-figures --checkpoint-every "$every" --until "$until" "$@" ||
      fail "the run stopped at --until $until did not exit 0"
    grep -q '"complete": false' "$out/pieces/summary.json" || fail "the stopped run says it is complete"
    ;;
  kill)
    "$fracviz" "$scene" -o "$out/pieces" -q --no-figures --checkpoint-every "$every" "$@" &
    pid=$!
    for _ in $(seq 6000); do  # up to 60 s for the first checkpoint
      [ -e "$out/pieces/checkpoint.h5" ] && break
      sleep 0.01
    done
    [ -e "$out/pieces/checkpoint.h5" ] || { kill -9 $pid; fail "no checkpoint was written within 60 s"; }
    sleep 0.1  # past the checkpoint: the files have more than it recorded
    kill -9 $pid 2>/dev/null || fail "the run ended before it could be killed: make it longer"
    wait $pid 2>/dev/null
    ls "$out"/pieces/*/*.partial >/dev/null 2>&1 || fail "the killed run left no .partial file: it was not mid-run"
    ;;
  *) fail "unknown mode $mode" ;;
esac
[ -e "$out/pieces/checkpoint.h5" ] || fail "the interrupted run left no checkpoint"
stopped_at=$(h5dump -a /time "$out/pieces/checkpoint.h5" 2>/dev/null | sed -n 's/.*(0): //p')
"$fracviz" --restart "$out/pieces/checkpoint.h5" -q --no-figures || fail "the restart failed"
[ -e "$out/pieces/checkpoint.h5" ] && fail "the restarted run, complete, left its checkpoint behind"

report=$("${CMAKE:-cmake}" -D "FIRST=$out/whole" -D "SECOND=$out/pieces" -D "H5DIFF=$h5diff" \
  -P "$(dirname "$0")/compare_outputs.cmake" 2>&1) || fail "$(echo "$report" | head -8)"
echo "stopped at t = ${stopped_at:-?} s ($mode), restarted: ${report#-- }"
