#!/usr/bin/env bash
# Dense-packing benchmark (the packing engine's speed): fracviz against Debian's LAMMPS on the same scene.
# n^3 spheres on a cubic lattice settling under gravity in a box of 6 walls (bench/dense_scene.cpp
# writes both codes' inputs). fracviz is measured with its fixed-step packing engine
# (engine/packing/PackingWorld.hpp, driver bench/packing_run.cpp: fracviz_packing_run), which times the steps
# alone as LAMMPS' "Loop time" does. For each n and case, REPEATS rounds that alternate the codes:
# packing 1 thread, LAMMPS gran/hooke/history, packing 2 threads, LAMMPS pair granular, and LAMMPS
# gran/hooke/history on 2 MPI ranks (the two-core comparison with packing 2 threads). Cases:
#   linear-off        packing 1t and 2t, LAMMPS hooke and granular
#   linear-on         friction on: each code its own friction model (not the same physics; bench/README.md)
#   fractional-fast   packing 1t and 2t (LAMMPS has no fractional law), FRACTIONAL_STEPS steps
#   fractional-exact  packing 1t at the --exact-n sizes only, EXACT_STEPS steps (it is O(steps^2))
# Optionally (--event-n) the event-located engine too, the `fracviz` command line (World), at a few steps.
# Writes bench/REPORT.md: medians, ns per particle-step, the ratios against their targets,
# peak RSS, contacts at the end, the CPU, load averages, the commands. bench/README.md explains it all.
# No timing assertions.
#
# Usage: bench/dense.sh [--quick] [--n "20 40 60"] [--steps S] [--repeats R] [--cases "..."]
#                       [--threads "1 2"] [--skin M] [--fractional-n "LIST"] [--fractional-steps S]
#                       [--exact-n "20"] [--exact-steps S] [--event-n "LIST"] [--fracviz-steps S]
#                       [--fracviz-repeats R] [--log held|stream] [--lammps-ranks "1 2"] [--no-build]
#                       [--no-lammps] [--report FILE] [--keep DIR]
# Env: BUILD_DIR (default: the release preset's build/release), DENSE_TIMEOUT (seconds per run, default 0 = none).
{ # the whole script is read before it runs, so editing it during a (long) run cannot derail it
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

n_list="20 40 60"         # N = 8,000, 64,000, 216,000
steps=1000                # linear packing runs and LAMMPS
repeats=3
cases="linear-off linear-on fractional-fast fractional-exact"
threads_list="1 2"        # packing engine thread counts (the exact case runs at the first only)
skin=""                   # packing skin in m; default the engine's: a tenth of d, as LAMMPS' neighbor 0.0003
fractional_n=""           # default: n_list
fractional_steps=""       # default: steps, so that fractional-fast / linear-off compares the same settling (its contacts)
exact_n="20"
exact_steps=200
event_n=""                # the event engine (`fracviz` CLI): off by default, ~2e4 times slower than LAMMPS
fracviz_steps=5
fracviz_repeats=""        # default: repeats
log_mode=held             # the packing runs' collision log: held in memory, or streamed to a file as fracviz does
build=1
lammps=1
lammps_ranks="1 2"        # gran/hooke/history at these MPI rank counts (pair granular at 1 only)
report="$root/bench/REPORT.md"
keep=""
quick=0
invocation="bench/dense.sh $*"
[ -n "${BUILD_DIR:-}" ] && invocation="BUILD_DIR=$BUILD_DIR $invocation"
[ -n "${DENSE_TIMEOUT:-}" ] && invocation="DENSE_TIMEOUT=$DENSE_TIMEOUT $invocation"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; n_list="20"; steps=200; repeats=1; exact_steps=50; fracviz_steps=3; shift ;;
    --n) n_list=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    --threads) threads_list=$2; shift 2 ;;
    --skin) skin=$2; shift 2 ;;
    --fractional-n) fractional_n=$2; shift 2 ;;
    --fractional-steps) fractional_steps=$2; shift 2 ;;
    --exact-n) exact_n=$2; shift 2 ;;
    --exact-steps) exact_steps=$2; shift 2 ;;
    --event-n|--fracviz-n) event_n=$2; shift 2 ;;
    --fracviz-steps) fracviz_steps=$2; shift 2 ;;
    --fracviz-repeats) fracviz_repeats=$2; shift 2 ;;
    --log) log_mode=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --no-lammps) lammps=0; shift ;;
    --lammps-ranks) lammps_ranks=$2; shift 2 ;;
    --report) report=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "dense.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
case $log_mode in held|stream) ;; *) echo "dense.sh: --log must be held or stream, got $log_mode" >&2; exit 2 ;; esac
for r in $lammps_ranks; do
  case $r in 1|2) ;; *) echo "dense.sh: --lammps-ranks takes 1 and 2, got $r" >&2; exit 2 ;; esac
done
fractional_n=${fractional_n:-$n_list}
fractional_steps=${fractional_steps:-$steps}
fracviz_repeats=${fracviz_repeats:-$repeats}
timeout_s=${DENSE_TIMEOUT:-0}
[ -n "$event_n" ] && { [ "$fracviz_steps" -ge 2 ] || { echo "dense.sh: --fracviz-steps must be >= 2 (1 step is the setup run)" >&2; exit 2; }; }
for c in $cases; do
  case $c in linear-off|linear-on|fractional-fast|fractional-exact) ;; *) echo "dense.sh: unknown case $c" >&2; exit 2 ;; esac
done
first_threads=${threads_list%% *}

# --- tools: LAMMPS (Debian's lammps, binary lmp) and GNU time --------------------------------------
install_pkg() {  # install_pkg PACKAGE: apt-get as root, else ask for it
  if [ "$(id -u)" -eq 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y "$1" >/dev/null || {
      apt-get update >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y "$1" >/dev/null; }
  else
    echo "dense.sh: $1 is missing: sudo apt-get install $1" >&2; exit 1
  fi
}
[ -x /usr/bin/time ] || install_pkg time
if [ "$lammps" = 1 ] && ! command -v lmp >/dev/null; then install_pkg lammps; fi
if [ "$lammps" = 1 ] && [ "$lammps_ranks" != 1 ] && ! command -v mpirun >/dev/null; then install_pkg openmpi-bin; fi

# --- build: Release packing driver and scene generator (and the fracviz CLI for --event-n) ---------
targets="fracviz_packing_run fracviz_dense_scene"
[ -n "$event_n" ] && targets="$targets fracviz"
if [ -n "${BUILD_DIR:-}" ]; then
  build_dir=$BUILD_DIR
  if [ "$build" = 1 ]; then
    cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DFRACVIZ_BUILD_TESTS=OFF >/dev/null
    # shellcheck disable=SC2086  # targets is a list
    cmake --build "$build_dir" -j2 --target $targets >/dev/null
  fi
else
  build_dir=$root/build/release
  if [ "$build" = 1 ]; then
    cmake --preset release >/dev/null
    # shellcheck disable=SC2086
    cmake --build --preset release -j2 --target $targets >/dev/null
  fi
fi
fracviz=$build_dir/app/fracviz
packing=$build_dir/bench/fracviz_packing_run
generator=$build_dir/bench/fracviz_dense_scene
if [ ! -x "$packing" ] || [ ! -x "$generator" ]; then
  echo "dense.sh: no $packing or $generator (build first, or set BUILD_DIR)" >&2; exit 1
fi
[ -z "$event_n" ] || [ -x "$fracviz" ] || { echo "dense.sh: no $fracviz (needed by --event-n)" >&2; exit 1; }

if [ -n "$keep" ]; then work=$keep; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
results=$work/results.tsv
: >"$results"   # columns: see `header` below
header="n case code repeat threads steps ns_wall ns_cpu rss_kb setup_s pair_per_sphere wall_contacts neighbour_builds kinetic_energy_J extra note"
commands=$work/commands.txt
: >"$commands"
messages=$work/messages.txt
: >"$messages"
cores=$(nproc)             # before OMP_NUM_THREADS, which GNU nproc honours
export OMP_NUM_THREADS=1   # LAMMPS: one thread per MPI rank; the packing runs get --threads
load_start=$(cut -d' ' -f1-3 /proc/loadavg)
started=$(date +%s)
: >"$work/loads.txt"   # the 1-minute load average at the start of every round

timed() {  # timed OUT CMD...: runs CMD with GNU time; OUT gets "wall user sys maxrss_kb"; returns CMD's status
  local out=$1; shift
  local status=0
  if [ "$timeout_s" -gt 0 ]; then
    # --foreground: the signal goes to CMD alone (fracviz ends at once on a second SIGTERM, which timeout's
    # process-group signal would be); SIGTERM lets fracviz finish its step and write, -k kills it 10 min later
    /usr/bin/time -f '%e %U %S %M' -o "$out" timeout --foreground -k 600 "$timeout_s" "$@" || status=$?
  else
    /usr/bin/time -f '%e %U %S %M' -o "$out" "$@" || status=$?
  fi
  tail -n 1 "$out" >"$out.tmp" && mv "$out.tmp" "$out"   # GNU time prepends a line when CMD fails
  return $status
}

# note_command CMD...: the command as run, once, with the work directory written WORK; note_line LINE: as given
note_line() {
  local line=${1//"$work"/WORK}
  grep -qxF -- "$line" "$commands" || echo "$line" >>"$commands"
}
note_command() { local line; line=$(quote "$@"); note_line "$line"; }
quote() {  # quote ARGS...: the words as a shell would need them, single-quoted only where needed
  local a out=""
  for a in "$@"; do
    if [[ $a =~ ^[A-Za-z0-9_./=:,+@%-]+$ ]]; then out="$out $a"; else out="$out '${a//\'/\'\\\'\'}'"; fi
  done
  printf '%s' "${out# }"
}

in_list() { case " $2 " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }

# row FIELDS...: one results line (16 fields, tab-separated)
row() { local IFS=$'\t'; echo "$*" >>"$results"; }

# generate DIR n law friction steps [memory]: the scene files DIR/scene.*
generate() {
  local dir=$1 n=$2 law=$3 friction=$4 s=$5 memory=${6:-}
  mkdir -p "$dir"
  local cmd=("$generator" --n "$n" --law "$law" --friction "$friction" --steps "$s" --out "$dir/scene")
  [ -n "$memory" ] && cmd+=(--memory "$memory")
  note_command "${cmd[@]}"
  "${cmd[@]}" >"$dir/generator.txt"
}

# packing_cmd DIR steps threads: the packing driver's command line into the array pcmd
packing_cmd() {
  pcmd=("$packing" "$1/scene/scene.json" --steps "$2" --threads "$3")
  [ -n "$skin" ] && pcmd+=(--skin "$skin")
  # streamed: the rows go to a file of the run's own, removed once the run is read
  [ "$log_mode" = stream ] && pcmd+=(--log-file "$1/collisions_$3t.csv")
  return 0
}

# run_packing DIR n case repeat threads steps: one timed packing-engine run; the step time is its own
run_packing() {
  local dir=$1 n=$2 case=$3 rep=$4 t=$5 s=$6
  local N=$((n * n * n)) status=0 code="packing-${5}t" pcmd
  packing_cmd "$dir" "$s" "$t"
  note_command /usr/bin/time -f '%e %U %S %M' "${pcmd[@]}"
  rm -f "$dir/collisions_${t}t.csv"  # the run before's (a repeat): --log-file takes a new file
  timed "$dir/time_packing_$t.txt" "${pcmd[@]}" >"$dir/packing_$t.txt" 2>"$dir/packing_$t.err" || status=$?
  rm -f "$dir/collisions_${t}t.csv"
  local line; line=$(grep -m1 '^packing: ' "$dir/packing_$t.txt" || true)
  if [ $status -ne 0 ] || [ -z "$line" ]; then
    local why="exit $status"; [ $status -eq 124 ] && why="stopped after DENSE_TIMEOUT = $timeout_s s"
    why="$why: $(tail -n 1 "$dir/packing_$t.err" 2>/dev/null || true)"
    if [ $status -eq 1 ] && grep -q 'friction is not implemented' "$dir/packing_$t.err"; then
      # refused at setup, as it will be at every thread count: one row per thread count, no more runs
      echo "- N = $N, $case: the packing engine's message (exit 1): ${why#exit 1: }" >>"$messages"
      why="not supported: the packing engine has no friction yet"
      echo "  packing n=$n $case: $why"
      for t in $pthreads; do row "$n" "$case" "packing-${t}t" - "$t" "$s" nan nan nan nan nan nan nan nan - "$why"; done
      refused=1
      return 0
    fi
    echo "  $code n=$n $case: $why" >&2
    row "$n" "$case" "$code" "$rep" "$t" "$s" nan nan nan nan nan nan nan nan - "$why"
    return 0
  fi
  read -r _ user sys rss <"$dir/time_packing_$t.txt"
  echo "$line" | awk -v n="$n" -v c="$case" -v code="$code" -v r="$rep" -v N="$N" -v cpu="$(awk "BEGIN { print $user + $sys }")" \
      -v rss="$rss" 'BEGIN { OFS = "\t" }
    { for (i = 2; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] } }
    END { # cpu: user + system of the whole process less the (single-threaded) setup, per particle-step;
          # GNU time counts in 10 ms, so only for steps of 1 s or more
          ns_cpu = (v["steps"] > 0 && v["seconds"] >= 1) ? (cpu - v["setup_seconds"]) / (N * v["steps"]) * 1e9 : "nan"
          print n, c, code, r, v["threads"], v["steps"], v["ns_per_particle_step"], (ns_cpu == "nan") ? ns_cpu : sprintf("%.6g", ns_cpu), rss,
                v["setup_seconds"], v["pair_contacts_per_sphere"], v["wall_contacts"], v["neighbour_builds"],
                v["kinetic_energy"], "ended " v["collisions_ended"] ", engine RSS " v["engine_rss_mb"] " MB" \
                (v["memory_exponentials"] > 0 ? ", fixed-step memory " v["memory_exponentials"] " exponentials, " v["memory_record_bytes"] " B per collision" : "") \
                (v["threads"] > 1 ? ", thread shares " v["thread_shares"] : ""), "-" }' >>"$results"
  printf '    %s: %s ns/particle-step, %s MB\n' "$code" "$(echo "$line" | sed -n 's/.*ns_per_particle_step=\([^ ]*\).*/\1/p')" "$((rss / 1024))"
}

# run_lammps DIR n case repeat style [ranks]: one timed LAMMPS run; the loop time is LAMMPS' own.
# On 2 ranks it runs under mpirun (its code: lammps-STYLE-2r; the peak RSS is the largest rank's).
run_lammps() {
  local dir=$1 n=$2 case=$3 rep=$4 style=$5 ranks=${6:-1}
  local N=$((n * n * n)) status=0 code="lammps-$5" tag=$5 launch=()
  if [ "$ranks" -gt 1 ]; then
    code="lammps-$style-${ranks}r"; tag="$style-${ranks}r"
    launch=(mpirun -np "$ranks" --oversubscribe)
    [ "$(id -u)" -eq 0 ] && launch+=(--allow-run-as-root)
  fi
  note_line "cd $(quote "$dir/scene") && OMP_NUM_THREADS=1 $(quote /usr/bin/time -f '%e %U %S %M' "${launch[@]}" lmp -nocite -in "scene.$style.lmp" -log "../lammps_$tag.log" -screen none)"
  (cd "$dir/scene" && timed "../time_$tag.txt" "${launch[@]}" lmp -nocite -in "scene.$style.lmp" -log "../lammps_$tag.log" -screen none) || status=$?
  if [ $status -ne 0 ]; then
    local why; why="exit $status ($(grep -m1 ERROR "$dir/lammps_$tag.log" || true))"
    echo "  $code n=$n $case: $why" >&2
    row "$n" "$case" "$code" "$rep" "$ranks" "$steps" nan nan nan nan nan nan nan nan - "$why"
    return 0
  fi
  read -r wall _ _ rss <"$dir/time_$tag.txt"
  # "Loop time of T on P procs for S steps with N atoms" (the first: the timed run, not the run 0),
  # then "C% CPU use with P MPI tasks x 1 OpenMP threads" (per task), "Neighbor list builds = B";
  # the thermo line "S N KE" at the end of the run; the contacts line printed after the run 0
  awk -v n="$n" -v c="$case" -v r="$rep" -v N="$N" -v S="$steps" -v code="$code" -v P="$ranks" -v wall="$wall" -v rss="$rss" '
    BEGIN { OFS = "\t" }
    /^Loop time of/ { if (!loop) loop = $4; inrun = 0 }
    inrun && $1 == S && NF >= 3 && !ke { ke = $3 }
    /^ *Step +Atoms +KinEng/ && !loop { inrun = 1 }
    /% CPU use with/ && !cpu { cpu = $1; sub("%", "", cpu) }
    /^Neighbor list builds/ && builds == "" { builds = $5 }
    /^contacts: pair contacts per sphere/ { z = $6; sub(",", "", z); w = $9 }
    END { print n, c, code, r, P, S, sprintf("%.6g", loop / (N * S) * 1e9), sprintf("%.6g", loop * cpu / 100 * P / (N * S) * 1e9),
                rss, sprintf("%.4g", wall - loop), z, w, builds, ke, "-", "-" }' "$dir/lammps_$tag.log" >>"$results"
  printf '    %s: %s ns/atom-step\n' "$code" "$(tail -n 1 "$results" | cut -f7)"
}

# run_event DIR n case repeat: the event engine (`fracviz` CLI): one timed run at fracviz_steps, one at 1 step
run_event() {
  local dir=$1 n=$2 case=$3 rep=$4
  local N=$((n * n * n)) status=0
  note_command /usr/bin/time -f '%e %U %S %M' "$fracviz" "$dir/full/scene.json" -o "$dir/out_full" --force --no-figures
  timed "$dir/time_full.txt" "$fracviz" "$dir/full/scene.json" -o "$dir/out_full" --force --no-figures \
    >"$dir/fracviz_full.txt" 2>"$dir/fracviz_full.err" || status=$?
  if [ $status -ne 0 ]; then
    local why="exit $status"
    if [ $status -eq 124 ]; then  # DENSE_TIMEOUT: fracviz stops cleanly on SIGTERM; summary.json has the time reached
      local reached done_line dt
      reached=$( (grep -m1 -o '"time_reached": [^,]*' "$dir/out_full/summary.json" 2>/dev/null || true) | sed 's/.*: //')
      done_line=$( (grep -m1 '^base: ' "$dir/fracviz_full.txt" || true) | sed 's/^base: //; s/ (stopped.*//')
      dt=$(sed -n 's/^dt=//p' "$dir/full/scene.params")
      why="stopped after DENSE_TIMEOUT = $timeout_s s at t = ${reached:-?} s of $(awk "BEGIN { print $fracviz_steps * $dt }") s (${done_line:-no summary})"
    fi
    echo "  fracviz-event n=$n $case: $why ($(tail -n 1 "$dir/fracviz_full.err" 2>/dev/null || true))" >&2
    row "$n" "$case" fracviz-event "$rep" 1 "$fracviz_steps" nan nan nan nan nan nan nan nan - "$why"
    return 0
  fi
  note_command /usr/bin/time -f '%e %U %S %M' "$fracviz" "$dir/setup/scene.json" -o "$dir/out_setup" --force --no-figures
  timed "$dir/time_setup.txt" "$fracviz" "$dir/setup/scene.json" -o "$dir/out_setup" --force --no-figures \
    >"$dir/fracviz_setup.txt" 2>"$dir/fracviz_setup.err" || true
  read -r w1 u1 s1 rss <"$dir/time_full.txt"
  read -r w0 u0 s0 _ <"$dir/time_setup.txt"
  # "base: C collisions, S steps, E events, F frames"
  local line; line=$(grep -m1 '^base: ' "$dir/fracviz_full.txt" || true)
  local fsteps fevents
  fsteps=$(echo "$line" | sed -n 's/.* \([0-9]*\) steps,.*/\1/p'); fevents=$(echo "$line" | sed -n 's/.* \([0-9]*\) events,.*/\1/p')
  # contacts at the end: the collisions still going (end_criterion "unfinished"), pairs and walls
  local contacts
  contacts=$(awk -F, -v N="$N" 'NR > 1 && $8 == "unfinished" { if ($4 == 1) w++; else p++ }
                               END { printf "%.6g %d", 2 * p / N, w }' "$dir/out_full/base/collisions.csv")
  awk -v n="$n" -v c="$case" -v r="$rep" -v N="$N" -v S="$fracviz_steps" -v w1="$w1" -v w0="$w0" \
      -v c1="$(awk "BEGIN{print $u1+$s1}")" -v c0="$(awk "BEGIN{print $u0+$s0}")" -v rss="$rss" \
      -v ct="$contacts" -v fs="${fsteps:-?}" -v fe="${fevents:-?}" 'BEGIN {
        split(ct, k, " "); OFS = "\t"
        print n, c, "fracviz-event", r, 1, S, sprintf("%.6g", (w1 - w0) / (N * (S - 1)) * 1e9), sprintf("%.6g", (c1 - c0) / (N * (S - 1)) * 1e9),
              rss, sprintf("%.4g", w0), k[1], k[2], "-", "-", "engine steps/events " fs "/" fe, "-" }' >>"$results"
  printf '    fracviz-event: %s ns/particle-step\n' "$(tail -n 1 "$results" | cut -f7)"
  rm -rf "$dir/out_setup"
}

echo "dense benchmark: n = $n_list, $steps steps (fractional fast: $fractional_steps at n = $fractional_n; exact: $exact_steps at n = $exact_n),"
echo "  $repeats repeats, packing threads: $threads_list, cases: $cases${event_n:+; event engine at n = $event_n, $fracviz_steps steps}"
echo "work directory: $work; load average $load_start"
for n in $n_list; do
  for case in $cases; do
    dir=$work/n$n/$case
    law=${case%%-*}; variant=${case#*-}
    case $law in
      linear) friction=$variant; memory=""; s=$steps; pthreads=$threads_list ;;
      *) friction=off; memory=$variant
         if [ "$variant" = fast ]; then s=$fractional_steps; in_list "$n" "$fractional_n" || continue; pthreads=$threads_list
         else s=$exact_steps; in_list "$n" "$exact_n" || continue; pthreads=$first_threads; fi ;;
    esac
    run_lm=0; [ "$lammps" = 1 ] && [ "$law" = linear ] && run_lm=1
    run_ev=0; in_list "$n" "$event_n" && run_ev=1
    generate "$dir/scene" "$n" "$law" "$friction" "$s" "$memory"
    if [ $run_ev = 1 ]; then
      generate "$dir/full" "$n" "$law" "$friction" "$fracviz_steps" "$memory"
      generate "$dir/setup" "$n" "$law" "$friction" 1 "$memory"
    fi
    # the order in a round: packing t1, LAMMPS hooke, packing t2, LAMMPS granular (alternating)
    order=""; lstyles=""; [ $run_lm = 1 ] && lstyles="hooke granular"
    # shellcheck disable=SC2086  # pthreads is a list
    set -- $pthreads
    for style in $lstyles; do
      if [ $# -gt 0 ]; then order="$order packing:$1"; shift; fi
      order="$order lammps:$style"
    done
    for t in "$@"; do order="$order packing:$t"; done
    if [ $run_lm = 1 ]; then
      for r in $lammps_ranks; do [ "$r" -gt 1 ] && order="$order lammps:hooke:$r"; done
    fi
    refused=0   # set by run_packing when the engine refuses the scene (friction): no more packing runs here
    rounds=$repeats
    [ $run_ev = 1 ] && [ "$fracviz_repeats" -gt "$rounds" ] && rounds=$fracviz_repeats
    for rep in $(seq "$rounds"); do
      load1=$(cut -d' ' -f1 /proc/loadavg); echo "$load1" >>"$work/loads.txt"
      echo "  n=$n $case round $rep/$rounds ($(( $(date +%s) - started )) s, load $load1)"
      [ $run_ev = 1 ] && [ "$rep" -le "$fracviz_repeats" ] && run_event "$dir" "$n" "$case" "$rep"
      [ "$rep" -le "$repeats" ] || continue
      for item in $order; do
        case $item in
          packing:*) [ "$refused" = 0 ] && run_packing "$dir" "$n" "$case" "$rep" "${item#packing:}" "$s" ;;
          lammps:*:*) item=${item#lammps:}; run_lammps "$dir" "$n" "$case" "$rep" "${item%%:*}" "${item#*:}" ;;
          lammps:*) run_lammps "$dir" "$n" "$case" "$rep" "${item#lammps:}" ;;
        esac
      done
    done
    if [ $run_ev = 1 ] && [ $run_lm = 1 ] && [ "$fracviz_steps" != "$steps" ]; then
      # the event engine runs fewer steps: LAMMPS once more at its step count, untimed, for the contacts at the same time
      generate "$dir/lammps_short" "$n" "$law" "$friction" "$fracviz_steps"
      (cd "$dir/lammps_short" && lmp -nocite -in scene.hooke.lmp -log ../lammps_short.log -screen none) &&
        awk -v n="$n" -v c="$case" -v S="$fracviz_steps" 'BEGIN { OFS = "\t" }
          /^contacts: pair contacts per sphere/ { z = $6; sub(",", "", z); w = $9 }
          END { print n, c, "lammps-hooke@" S, "-", 1, S, "nan", "nan", "nan", "nan", z, w, "nan", "nan", "-", "untimed: the contacts after the event engine'"'"'s step count" }' \
          "$dir/lammps_short.log" >>"$results"
      rm -rf "$dir/lammps_short"
    fi
    rm -f "$dir/scene/scene.json" "$dir/scene/scene.data"
    [ $run_ev = 1 ] && rm -rf "$dir/out_full" "$dir/full/scene.json" "$dir/setup/scene.json" "$dir/full/scene.data" "$dir/setup/scene.data"
  done
done
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
elapsed=$(( $(date +%s) - started ))

# --- report -------------------------------------------------------------------------------------
# medians per (n, case, code) over the repeats that ran: every numeric column; steps, extra and
# note from the first row; then the count of repeats
medians=$work/medians.tsv
awk -F'\t' '
  function median(list,   v, m, i, j, t) {
    m = split(list, v, " ")
    if (m == 0) return "nan"
    for (i = 2; i <= m; i++) { t = v[i] + 0; for (j = i - 1; j >= 1 && v[j] + 0 > t; j--) v[j + 1] = v[j]; v[j + 1] = t }
    return (m % 2) ? v[(m + 1) / 2] : (v[m / 2] + v[m / 2 + 1]) / 2
  }
  function isnum(x) { return x ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ }
  { key = $1 "\t" $2 "\t" $3
    if (!(key in seen)) { seen[key] = 1; order[++k] = key; th[key] = $5; st[key] = $6; ex[key] = $15; note[key] = $16 }
    if ($7 != "nan") cnt[key]++
    for (f = 7; f <= 14; f++) if (isnum($f)) col[key, f] = col[key, f] " " $f }
  END { OFS = "\t"
        for (i = 1; i <= k; i++) { x = order[i]; line = x OFS th[x] OFS st[x]
          for (f = 7; f <= 14; f++) line = line OFS median(col[x, f])
          print line, ex[x], note[x], cnt[x] + 0 } }' "$results" >"$medians"
# medians.tsv: 1 n 2 case 3 code 4 threads 5 steps 6 ns_wall 7 ns_cpu 8 rss_kb 9 setup 10 pair 11 wall 12 builds 13 ke 14 extra 15 note 16 runs

cpu_model=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
lammps_version=$( (lmp -h 2>/dev/null || true) | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - \(.*\)$/\1/p' | head -n 1)
lammps_pkg=$(dpkg-query -W -f '${Version}' lammps 2>/dev/null || echo '?')
# read-only, and without the index refresh that could take the index lock
commit=$(git --no-optional-locks -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?')
dirty=$( (git --no-optional-locks -C "$root" status --porcelain --untracked-files=no 2>/dev/null || true) | wc -l)
compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[^=]*=//p' "$build_dir/CMakeCache.txt" 2>/dev/null | head -n 1)
compiler_version=$( ("${compiler:-c++}" --version 2>/dev/null || true) | head -n 1)
params=$( (ls "$work"/n*/linear-*/scene/scene.params "$work"/n*/*/scene/scene.params 2>/dev/null || true) | head -n 1)
p() { [ -n "$params" ] && sed -n "s/^$1=//p" "$params"; }
smallest=${n_list%% *}
largest=${n_list##* }

{
  echo "# Dense-packing benchmark: fracviz and LAMMPS"
  echo
  echo "<!-- generated by bench/dense.sh; edit bench/README.md, not this file -->"
  echo "Produced by \`$invocation\` on $(date -u +%Y-%m-%d) in $((elapsed / 60)) min $((elapsed % 60)) s:"
  echo "CPU $cpu_model, $cores cores; load average (1, 5, 15 min) $load_start at the start and $load_end at the end;"
  echo "the 1-minute load at the start of the $(wc -l <"$work/loads.txt") rounds: $(sort -g "$work/loads.txt" | awk 'NR == 1 { lo = $1 } { v[NR] = $1 } END { printf "min %s, median %s, max %s", lo, v[int((NR + 1) / 2)], v[NR] }')"
  echo "(the benchmark itself keeps one core busy, two during the 2-thread runs)."
  echo "fracviz at commit $commit ($([ "$dirty" -eq 0 ] && echo "clean tree" || echo "$dirty tracked files modified in the tree")), Release build in $build_dir (${compiler_version:-?});"
  echo "LAMMPS ${lammps_version:-?} (Debian lammps $lammps_pkg), \`lmp\` run directly on 1 MPI rank, and on 2 under \`mpirun\` (lammps-hooke-2r), OMP_NUM_THREADS=1."
  [ "$quick" = 1 ] && echo "**Quick mode**: one small size, few steps, one repeat; not a measurement to quote."
  if [ "$quick" = 0 ] && [ "$n_list" != "20 40 60" ]; then
    echo "**Not the full run** (N = 8,000, 64,000, 216,000): n = $n_list."
  fi
  echo
  echo "Scene (bench/dense_scene.cpp, details in bench/README.md): n^3 spheres d = $(p diameter) m, $(p density) kg/m^3,"
  echo "on a cubic lattice of spacing $(printf '%.8g' "$(p spacing)") m in a box of 6 walls of side n x spacing, gravity -9.81 z,"
  echo "random initial velocities up to $(p jitter) m/s per component (seed $(p seed)); k = $(p k) N/m, c = $(p c) N s/m"
  echo "(sphere-sphere and sphere-wall), dt = $(p dt) s: collision time $(printf '%.3g' "$(p tc_pair)") s = $(printf '%.0f' "$(p steps_per_collision_pair)") steps for a pair,"
  echo "$(printf '%.3g' "$(p tc_wall)") s = $(printf '%.0f' "$(p steps_per_collision_wall)") steps on a wall. Both codes: velocity Verlet, one force evaluation per step,"
  echo "a Verlet neighbour list with skin $(p skin) m (0.1 d)."
  echo "LAMMPS: gamma_n = c/m_eff = $(printf '%.6g' "$(p gamma_n_pair)") 1/s (pairs), $(printf '%.6g' "$(p gamma_n_wall)") 1/s (walls); pair granular: hooke, damping velocity, eta_n0 = c;"
  echo "both with limit_damping (R >= 0 as fracviz's linear law). Friction on: LAMMPS mu = $(p mu), kt = 2/7 kn, gamma_t = gamma_n/2 (tangential spring history); fracviz mu_s = $(p mu), its torsion-sliding and rolling friction without rolling resistance (not the same physics)."
  echo "Fractional (fracviz only): k = $(p k), c = $(printf '%.6g' "$(p fractional_c)") N s/m (= sqrt(k m/2): the linear law's time scale), a = $(p a),"
  echo "memory \"fast\" (sum of exponentials) or \"exact\" (the full history sums)."
  echo
  echo "Steps: linear packing runs and LAMMPS $steps; fractional-fast $fractional_steps (n = $fractional_n); fractional-exact $exact_steps"
  echo "(n = $exact_n, its cost per step grows with the contacts' age)${event_n:+; event engine $fracviz_steps (n = $event_n)}. $repeats rounds per n and case, the codes"
  echo "alternating within each round (packing ${first_threads}t, LAMMPS hooke, packing 2t, LAMMPS granular)."
  echo
  echo "Timing: fracviz's packing engine (\`fracviz_packing_run\`) times its steps alone with std::chrono::steady_clock"
  echo "(loading the JSON scene and building the world are \"setup\"); LAMMPS from its own \"Loop time\" (setup: the rest"
  echo "of its wall time, reading the data file and the final \`run 0\`). ns/particle-step = time / (N x steps), wall clock."
  echo "\"cpu\": LAMMPS' loop time times its reported CPU use; packing: user + system time of the process less its setup"
  echo "time, when the steps took 1 s or more (GNU time counts in 10 ms; approximate; at 2 threads it is the sum over"
  echo "both threads, spinning included). Peak RSS: GNU time's maximum resident set size of the whole process (with the"
  echo "scene loaded: the JSON parse is part of it). The packing runs' collision log: $( [ "$log_mode" = stream ] && echo "streamed to a file as the rows end, as the fracviz command line writes collisions.csv (--log stream)" || echo "held in memory (the default; --log stream streams it to a file, as the fracviz command line does)" ); LAMMPS keeps none. Medians over the repeats (count in the last column). Contacts at the end: pair contacts per sphere (2 x pairs / N) and sphere-wall"
  echo "contacts. **They differ slightly by definition**: LAMMPS' \`compute contact/atom\` counts every overlapping pair"
  echo "(and a sphere is on a wall when closer to it than its radius); the packing engine counts collisions in progress,"
  echo "and a pair whose force vanished while it still overlaps has ended in fracviz (eq25) but still counts in LAMMPS."
  echo "Neighbour builds: LAMMPS' \"Neighbor list builds\" of the run (the setup's build not counted); the packing engine's"
  echo "count includes its first build. Kinetic energy at the end (J): translational + rotational for the packing engine,"
  echo "LAMMPS' thermo \`ke\` (translational; without friction nothing spins)."
  echo
  echo "## Results"
  echo
  echo "| N | case | code | threads | steps | ns/particle-step (wall) | (cpu) | packing-1t / this | peak RSS (MB) | setup (s) | pair contacts per sphere | wall contacts | neighbour builds | kinetic energy (J) | runs, note |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  awk -F'\t' '
    function num(x, fmt) { return (x == "nan" || x == "") ? "" : sprintf(fmt, x) }
    { key = $1 "\t" $2; if ($3 == "packing-1t" && $6 != "nan") p1[key] = $6; line[NR] = $0 }
    END { for (i = 1; i <= NR; i++) { split(line[i], f, "\t"); key = f[1] "\t" f[2]
            ratio = (f[3] != "packing-1t" && (key in p1) && f[6] != "nan" && f[6] > 0) ? sprintf("%.3g", p1[key] / f[6]) : ""
            ns = (f[6] == "nan") ? "n/a" : sprintf("%.4g", f[6])
            extra = (f[14] == "-") ? "" : "; " f[14]
            note = (f[15] == "-") ? "" : "; " f[15]
            printf "| %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s%s%s |\n", f[1] ^ 3, f[2], f[3], f[4], f[5], ns,
                   num(f[7], "%.4g"), ratio, (f[8] == "nan" ? "" : sprintf("%.0f", f[8] / 1024)), num(f[9], "%.3g"), num(f[10], "%.4g"), num(f[11], "%d"),
                   num(f[12], "%d"), num(f[13], "%.6g"), f[16], extra, note } }' "$medians"
  echo
  echo "## Targets"
  echo
  echo "Wall-clock medians. Speedup = packing-1t / packing-2t. fractional / linear: the same n, 1 thread, fractional-fast"
  echo "at $fractional_steps steps against linear-off at $steps (a verdict only for the same step count: the contacts grow as the packing settles)."
  echo "N-scaling: ns/particle-step at N divided by that at N = $((smallest ** 3)); the target is for N = 216,000."
  echo "lammps-hooke-2r: gran/hooke/history on 2 MPI ranks, beside packing-2t on 2 threads (the two-core comparison). Peak RSS:"
  echo "GNU time's maximum resident set sizes (for 2 ranks the largest rank's), the target for N >= 64,000; the packing run's"
  echo "includes its collision log when it is held (--log: $log_mode)."
  if [ -n "$event_n" ]; then
    echo "fracviz-event: the event engine at $fracviz_steps steps; its targets are for N = 1000: at most 50 times packing-1t,"
    echo "and at most 2 times its own cost per particle-step at N = 216."
  fi
  echo
  echo "| quantity | N | value | target | verdict |"
  echo "|---|---|---|---|---|"
  awk -F'\t' -v nl="$n_list" -v evl="$event_n" -v small="$smallest" -v large="$largest" -v fsteps="$fractional_steps" -v lsteps="$steps" '
    { v[$1 "\t" $2 "\t" $3] = $6; rs[$1 "\t" $2 "\t" $3] = $8 }
    function get(n, c, code,   x) { x = n "\t" c "\t" code; return (x in v && v[x] != "nan" && v[x] > 0) ? v[x] : "" }
    function rss(n, c, code,   x) { x = n "\t" c "\t" code; return (x in rs && rs[x] != "nan" && rs[x] > 0) ? rs[x] : "" }
    function line(what, n, a, b, target, op, lim,   r, verdict) {
      if (a == "" || b == "") { printf "| %s | %d | n/a | %s | n/a |\n", what, n ^ 3, target; return }
      r = a / b
      verdict = (op == "<=") ? (r <= lim ? "met" : "not met") : (r >= lim ? "met" : "not met")
      if (target == "") verdict = ""
      printf "| %s | %d | %.3g | %s | %s |\n", what, n ^ 3, r, target, verdict }
    END { m = split(nl, ns, " ")
      for (j = 1; j <= m; j++) line("packing-1t / lammps-hooke (linear-off)", ns[j], get(ns[j], "linear-off", "packing-1t"), get(ns[j], "linear-off", "lammps-hooke"), "<= 0.6", "<=", 0.6)
      for (j = 1; j <= m; j++) line("packing-1t / lammps-hooke (linear-on: friction)", ns[j], get(ns[j], "linear-on", "packing-1t"), get(ns[j], "linear-on", "lammps-hooke"), "<= 1.0", "<=", 1.0)
      for (j = 1; j <= m; j++) line("packing-2t / lammps-hooke (linear-off)", ns[j], get(ns[j], "linear-off", "packing-2t"), get(ns[j], "linear-off", "lammps-hooke"), "", "<=", 1.0)
      for (j = 1; j <= m; j++) line("packing-2t / lammps-hooke-2r (linear-off)", ns[j], get(ns[j], "linear-off", "packing-2t"), get(ns[j], "linear-off", "lammps-hooke-2r"), "<= 0.7", "<=", 0.7)
      for (j = 1; j <= m; j++) line("packing-2t / lammps-hooke-2r (linear-on: friction)", ns[j], get(ns[j], "linear-on", "packing-2t"), get(ns[j], "linear-on", "lammps-hooke-2r"), "<= 0.7", "<=", 0.7)
      for (j = 1; j <= m; j++) line("2-thread speedup (linear-off)", ns[j], get(ns[j], "linear-off", "packing-1t"), get(ns[j], "linear-off", "packing-2t"), ">= 1.6", ">=", 1.6)
      for (j = 1; j <= m; j++) line("2-thread speedup (linear-on: friction)", ns[j], get(ns[j], "linear-on", "packing-1t"), get(ns[j], "linear-on", "packing-2t"), ">= 1.7", ">=", 1.7)
      for (j = 1; j <= m; j++) line("peak RSS packing-1t / lammps-hooke (linear-off)", ns[j], rss(ns[j], "linear-off", "packing-1t"), rss(ns[j], "linear-off", "lammps-hooke"), ns[j] ^ 3 >= 64000 ? "<= 1.5" : "", "<=", 1.5)
      for (j = 1; j <= m; j++) if (get(ns[j], "fractional-fast", "packing-1t") != "")
        line("2-thread speedup (fractional-fast)", ns[j], get(ns[j], "fractional-fast", "packing-1t"), get(ns[j], "fractional-fast", "packing-2t"), ">= 1.6", ">=", 1.6)
      for (j = 1; j <= m; j++)
        if (fsteps == lsteps) line("fractional-fast / linear-off (packing-1t)", ns[j], get(ns[j], "fractional-fast", "packing-1t"), get(ns[j], "linear-off", "packing-1t"), "<= 1.5", "<=", 1.5)
        else line("fractional-fast / linear-off (packing-1t), " fsteps " against " lsteps " steps", ns[j], get(ns[j], "fractional-fast", "packing-1t"), get(ns[j], "linear-off", "packing-1t"), "", "<=", 1.5)
      for (j = 1; j <= m; j++) if (get(ns[j], "fractional-exact", "packing-1t") != "")
        line("fractional-exact / fractional-fast (packing-1t)", ns[j], get(ns[j], "fractional-exact", "packing-1t"), get(ns[j], "fractional-fast", "packing-1t"), "", "<=", 1)
      for (j = 2; j <= m; j++) line("N-scaling packing-1t (linear-off)", ns[j], get(ns[j], "linear-off", "packing-1t"), get(small, "linear-off", "packing-1t"), "<= 1.25", "<=", 1.25)
      for (j = 2; j <= m; j++) line("N-scaling packing-2t (linear-off)", ns[j], get(ns[j], "linear-off", "packing-2t"), get(small, "linear-off", "packing-2t"), "<= 1.25", "<=", 1.25)
      for (j = 2; j <= m; j++) if (get(ns[j], "fractional-fast", "packing-1t") != "")
        line("N-scaling packing-1t (fractional-fast)", ns[j], get(ns[j], "fractional-fast", "packing-1t"), get(small, "fractional-fast", "packing-1t"), "<= 1.25", "<=", 1.25)
      for (j = 2; j <= m; j++) line("N-scaling lammps-hooke (linear-off), for reference", ns[j], get(ns[j], "linear-off", "lammps-hooke"), get(small, "linear-off", "lammps-hooke"), "", "<=", 1)
      e = split(evl, es, " ")
      for (j = 1; j <= e; j++) line("fracviz-event / packing-1t (linear-off)", es[j], get(es[j], "linear-off", "fracviz-event"), get(es[j], "linear-off", "packing-1t"), es[j] == 10 ? "<= 50" : "", "<=", 50)
      for (j = 2; j <= e; j++) line("N-scaling fracviz-event (linear-off), against N = " es[1] ^ 3, es[j], get(es[j], "linear-off", "fracviz-event"), get(es[1], "linear-off", "fracviz-event"), es[1] == 6 && es[j] == 10 ? "<= 2" : "", "<=", 2)
    }' "$medians"
  echo
  echo "Cost per particle-step as N grows (wall-clock ns, medians):"
  echo
  echo "| code | case |$(for n in $n_list; do printf ' N = %d |' $((n * n * n)); done)"
  echo "|---|---|$(for _ in $n_list; do printf -- '---|'; done)"
  awk -F'\t' -v nl="$n_list" '
    $3 !~ /@/ { key = $3 "\t" $2; if (!(key in seen)) { seen[key] = 1; order[++k] = key }; v[key "\t" $1] = $6 }
    END { m = split(nl, ns, " ")
          for (i = 1; i <= k; i++) { split(order[i], f, "\t"); line = "| " f[1] " | " f[2] " |"
            for (j = 1; j <= m; j++) { x = order[i] "\t" ns[j]; line = line " " ((x in v && v[x] != "nan") ? sprintf("%.4g", v[x]) : "") " |" }
            print line } }' "$medians"
  echo
  notes=$(awk -F'\t' '$16 != "-" && $16 != "" { x = sprintf("N = %d %s %s", $1 ^ 3, $2, $3)
                         if (!($16 in seen)) { seen[$16] = 1; order[++k] = $16 }
                         if (!((x, $16) in had)) { had[x, $16] = 1; where[$16] = where[$16] (where[$16] == "" ? "" : ", ") x } }
                       END { for (i = 1; i <= k; i++) printf "- %s: %s\n", order[i], where[order[i]] }' "$results")
  if [ -n "$notes" ] || [ -s "$messages" ]; then
    echo "Notes from the runs:"
    echo
    [ -n "$notes" ] && echo "$notes"
    sort -u "$messages"
    echo
  fi
  echo "## Commands"
  echo
  echo "As run, in order of first use (WORK: the work directory; each case's scene files are WORK/nN/CASE/scene/scene.*):"
  echo
  echo '```'
  cat "$commands"
  echo '```'
  lmpfile=$( (ls "$work"/n*/linear-off/scene/scene.hooke.lmp "$work"/n*/linear-*/scene/scene.hooke.lmp 2>/dev/null || true) | head -n 1)
  if [ -n "$lmpfile" ]; then
    echo
    echo "The LAMMPS inputs of the first linear case, gran/hooke/history and pair granular (friction $(sed -n 's/^friction=//p' "${lmpfile%.hooke.lmp}.params")):"
    echo
    echo '```'
    grep -E '^(pair_style|pair_coeff|fix|neighbor|neigh_modify|timestep|run) ' "$lmpfile"
    echo "# pair granular:"
    grep -E '^(pair_style|pair_coeff|fix +wallx) ' "${lmpfile%.hooke.lmp}.granular.lmp"
    echo '```'
  fi
  echo
  echo "Raw rows ($header):"
  echo
  echo '```'
  cat "$results"
  echo '```'
} >"$report"
echo "wrote $report ($elapsed s)"
# The committed report's targets table is also bench/README.md's results table: copied between its
# markers here, so that the two never disagree.
if [ "$report" = "$root/bench/REPORT.md" ]; then
  readme="$root/bench/README.md"
  awk -v report="$report" '
    /^<!-- results: bench\/dense.sh copies/ { print; while ((getline line < report) > 0) { if (line ~ /^## Targets/) on = 1; else if (on && line ~ /^\|/) { print line; seen = 1 } else if (seen) on = 0 }; skip = 1; next }
    /^<!-- end of results -->/ { skip = 0 }
    !skip { print }' "$readme" >"$readme.partial" && mv "$readme.partial" "$readme"
  echo "updated the results table of $readme"
fi
exit 0
}
