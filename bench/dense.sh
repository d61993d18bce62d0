#!/usr/bin/env bash
# Dense-packing benchmark (issue 7): fracviz against Debian's LAMMPS on the same scene.
# n^3 spheres on a cubic lattice settling under gravity in a box of 6 walls (bench/dense_scene.cpp
# writes both codes' inputs). For each n and case, REPEATS rounds of: fracviz at STEPS steps,
# fracviz at 1 step (its setup: parsing, building, the time-step trial, writing), LAMMPS
# gran/hooke/history, LAMMPS pair granular -- alternating, in one invocation. Writes bench/REPORT.md
# (medians, ns per particle-step, fracviz / LAMMPS, peak RSS, contacts per sphere at the end, CPU).
# bench/README.md explains the scene, the parameter mapping and the options. No timing assertions.
#
# Usage: bench/dense.sh [--quick] [--n "20 40 60"] [--steps S] [--repeats R] [--cases "..."]
#                       [--fracviz-n "20 40"] [--fracviz-steps S] [--fracviz-repeats R] [--no-build] [--no-lammps]
#                       [--report FILE] [--keep DIR]
# Env: BUILD_DIR (default: the release preset's build/release), DENSE_TIMEOUT (seconds per run, default 0 = none).
{ # the whole script is read before it runs, so editing it during a (long) run cannot derail it
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

n_list="20 40 60"         # N = 8,000, 64,000, 216,000
steps=2000
repeats=3
cases="linear-off linear-on fractional-exact fractional-fast"
fracviz_n=""              # default: n_list
fracviz_steps=""          # default: steps
fracviz_repeats=""        # default: repeats
build=1
lammps=1
report="$root/bench/REPORT.md"
keep=""
quick=0
invocation="bench/dense.sh $*"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; n_list="20"; steps=200; repeats=1; fracviz_steps=${fracviz_steps:-3}; shift ;;  # fracviz: before the first contacts
    --n) n_list=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --cases) cases=$2; shift 2 ;;
    --fracviz-n) fracviz_n=$2; shift 2 ;;
    --fracviz-steps) fracviz_steps=$2; shift 2 ;;
    --fracviz-repeats) fracviz_repeats=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --no-lammps) lammps=0; shift ;;
    --report) report=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "dense.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
fracviz_n=${fracviz_n:-$n_list}
fracviz_steps=${fracviz_steps:-$steps}
fracviz_repeats=${fracviz_repeats:-$repeats}
timeout_s=${DENSE_TIMEOUT:-0}
[ "$fracviz_steps" -ge 2 ] || { echo "dense.sh: --fracviz-steps must be >= 2 (1 step is the setup run)" >&2; exit 2; }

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

# --- build: Release fracviz and the scene generator ------------------------------------------------
if [ -n "${BUILD_DIR:-}" ]; then
  build_dir=$BUILD_DIR
  if [ "$build" = 1 ]; then
    cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DFRACVIZ_BUILD_TESTS=OFF >/dev/null
    cmake --build "$build_dir" -j2 --target fracviz fracviz_dense_scene >/dev/null
  fi
else
  build_dir=$root/build/release
  if [ "$build" = 1 ]; then
    cmake --preset release >/dev/null
    cmake --build --preset release -j2 --target fracviz fracviz_dense_scene >/dev/null
  fi
fi
fracviz=$build_dir/app/fracviz
generator=$build_dir/bench/fracviz_dense_scene
[ -x "$fracviz" ] && [ -x "$generator" ] || { echo "dense.sh: no $fracviz or $generator (build first, or set BUILD_DIR)" >&2; exit 1; }

if [ -n "$keep" ]; then work=$keep; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
results=$work/results.tsv
: >"$results"   # n case code repeat ns_wall ns_cpu rss_kb setup_s pair_per_sphere wall_contacts steps engine_steps/events note
cores=$(nproc)             # before OMP_NUM_THREADS, which GNU nproc honours
export OMP_NUM_THREADS=1   # one thread, one MPI rank (lmp is run directly, not through mpirun)
load_start=$(cut -d' ' -f1-3 /proc/loadavg)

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

in_list() { case " $2 " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }

# generate DIR n law friction steps [memory]: the scene files under DIR/scene.*
generate() {
  local dir=$1 n=$2 law=$3 friction=$4 s=$5 memory=${6:-}
  mkdir -p "$dir"
  "$generator" --n "$n" --law "$law" --friction "$friction" --steps "$s" --out "$dir/scene" \
    ${memory:+--memory "$memory"} >"$dir/generator.txt"
}

# run_fracviz DIR n case repeat memory_note: one timed run at fracviz_steps, one at 1 step
run_fracviz() {
  local dir=$1 n=$2 case=$3 rep=$4 note=$5
  local N=$((n * n * n)) status=0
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
    [ "$note" = "-" ] || why="$why; $note"
    echo "  fracviz n=$n $case: $why ($(tail -n 1 "$dir/fracviz_full.err" 2>/dev/null || true))" >&2
    printf '%s\t%s\tfracviz\t%s\tnan\tnan\tnan\tnan\tnan\tnan\tnan\tnan\t%s\n' "$n" "$case" "$rep" "$why" >>"$results"
    return 0
  fi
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
      -v ct="$contacts" -v fs="${fsteps:-?}" -v fe="${fevents:-?}" -v note="$note" 'BEGIN {
        split(ct, k, " ");
        printf "%s\t%s\tfracviz\t%s\t%.6g\t%.6g\t%s\t%.4g\t%s\t%s\t%s\t%s/%s\t%s\n", n, c, r,
               (w1 - w0) / (N * (S - 1)) * 1e9, (c1 - c0) / (N * (S - 1)) * 1e9, rss, w0, k[1], k[2], S, fs, fe, note }' >>"$results"
  rm -rf "$dir/out_setup"
}

# run_lammps DIR n case repeat style: one timed LAMMPS run; the loop time is LAMMPS' own
run_lammps() {
  local dir=$1 n=$2 case=$3 rep=$4 style=$5
  local N=$((n * n * n)) status=0
  (cd "$dir/lammps" && timed "../time_$style.txt" lmp -nocite -in "scene.$style.lmp" -log "../lammps_$style.log" -screen none) || status=$?
  if [ $status -ne 0 ]; then
    echo "  lammps-$style n=$n $case: exit $status ($(grep -m1 ERROR "$dir/lammps_$style.log" || true))" >&2
    printf '%s\t%s\tlammps-%s\t%s\tnan\tnan\tnan\tnan\tnan\tnan\tnan\tnan\t%s\n' "$n" "$case" "$style" "$rep" "exit $status" >>"$results"
    return 0
  fi
  read -r wall _ _ rss <"$dir/time_$style.txt"
  # "Loop time of T on 1 procs for S steps with N atoms" (the first: the timed run, not the run 0),
  # then "Performance: ..." and "P% CPU use with 1 MPI tasks x 1 OpenMP threads"
  awk -v n="$n" -v c="$case" -v r="$rep" -v N="$N" -v S="$steps" -v st="$style" -v wall="$wall" -v rss="$rss" '
    /^Loop time of/ && !loop { loop = $4 }
    /% CPU use with/ && !cpu { cpu = $1; sub("%", "", cpu) }
    /^contacts: pair contacts per sphere/ { z = $6; sub(",", "", z); w = $9 }
    END { printf "%s\t%s\tlammps-%s\t%s\t%.6g\t%.6g\t%s\t%.4g\t%s\t%s\t%s\t-\t-\n", n, c, st, r,
          loop / (N * S) * 1e9, loop * cpu / 100 / (N * S) * 1e9, rss, wall - loop, z, w, S }' "$dir/lammps_$style.log" >>"$results"
}

echo "dense benchmark: n = $n_list (fracviz: $fracviz_n), $steps steps (fracviz: $fracviz_steps), $repeats repeats (fracviz: $fracviz_repeats), cases: $cases"
echo "work directory: $work"
for n in $n_list; do
  for case in $cases; do
    dir=$work/n$n/$case
    law=${case%%-*}; variant=${case#*-}
    note="-"
    case $law in
      linear) friction=$variant; memory="" ;;
      fractional) friction=off; memory=$variant ;;
      *) echo "dense.sh: unknown case $case" >&2; exit 2 ;;
    esac
    run_fr=0; in_list "$n" "$fracviz_n" && run_fr=1
    run_lm=0; [ "$lammps" = 1 ] && [ "$law" = linear ] && run_lm=1
    [ $run_fr = 1 ] || [ $run_lm = 1 ] || continue
    if [ $run_fr = 1 ]; then
      generate "$dir/full" "$n" "$law" "$friction" "$fracviz_steps" "$memory"
      generate "$dir/setup" "$n" "$law" "$friction" 1 "$memory"
      if [ -n "$memory" ] && ! "$fracviz" "$dir/setup/scene.json" -o "$dir/probe" --force --no-figures --quiet >/dev/null 2>"$dir/probe.err"; then
        if grep -q 'memory: unknown key\|unknown key.*memory' "$dir/probe.err"; then
          if [ "$memory" = exact ]; then  # the loader has no "memory" key yet: its one memory is the exact sums
            generate "$dir/full" "$n" "$law" "$friction" "$fracviz_steps"
            generate "$dir/setup" "$n" "$law" "$friction" 1
            note="no memory key in the loader: its default (exact sums)"
          else
            echo "  n=$n $case: skipped, this fracviz has no \"memory\": \"$memory\" ($(tail -n 1 "$dir/probe.err"))"
            printf '%s\t%s\tfracviz\t-\tnan\tnan\tnan\tnan\tnan\tnan\tnan\tnan\t%s\n' "$n" "$case" "not supported by this build" >>"$results"
            run_fr=0
          fi
        fi
      fi
      rm -rf "$dir/probe"
    fi
    [ $run_fr = 1 ] || [ $run_lm = 1 ] || continue
    if [ $run_lm = 1 ]; then
      generate "$dir/lammps" "$n" "$law" "$friction" "$steps"
    fi
    rounds=0
    [ $run_lm = 1 ] && rounds=$repeats
    [ $run_fr = 1 ] && [ "$fracviz_repeats" -gt "$rounds" ] && rounds=$fracviz_repeats
    for rep in $(seq "$rounds"); do
      echo "  n=$n $case round $rep/$rounds"
      [ $run_fr = 1 ] && [ "$rep" -le "$fracviz_repeats" ] && run_fracviz "$dir" "$n" "$case" "$rep" "$note"
      if [ $run_lm = 1 ] && [ "$rep" -le "$repeats" ]; then
        run_lammps "$dir" "$n" "$case" "$rep" hooke
        run_lammps "$dir" "$n" "$case" "$rep" granular
      fi
    done
    if [ $run_lm = 1 ] && [ $run_fr = 1 ] && [ "$fracviz_steps" != "$steps" ]; then
      # fracviz runs fewer steps: LAMMPS once more at fracviz's step count, untimed, for the contacts at the same time
      generate "$dir/lammps_short" "$n" "$law" "$friction" "$fracviz_steps"
      (cd "$dir/lammps_short" && lmp -nocite -in scene.hooke.lmp -log ../lammps_short.log -screen none) &&
        awk -v n="$n" -v c="$case" -v S="$fracviz_steps" '/^contacts: pair contacts per sphere/ { z = $6; sub(",", "", z); w = $9 }
          END { printf "%s\t%s\tlammps-hooke@%s\t-\tnan\tnan\tnan\tnan\t%s\t%s\t%s\t-\tuntimed: the contacts after fracviz'"'"'s step count\n", n, c, S, z, w, S }' \
          "$dir/lammps_short.log" >>"$results"
      rm -f "$dir/lammps_short/scene.data"
    fi
    [ $run_fr = 1 ] && rm -rf "$dir/out_full" "$dir/full/scene.json" "$dir/setup/scene.json"
    [ $run_lm = 1 ] && rm -f "$dir/lammps/scene.data"
  done
done
load_end=$(cut -d' ' -f1-3 /proc/loadavg)

# --- report -------------------------------------------------------------------------------------
# medians per (n, case, code): ns_wall ns_cpu rss setup; contacts and steps from the first repeat
medians=$work/medians.tsv
awk -F'\t' '
  function median(list,   v, m, i, j, t) {
    m = split(list, v, " ")
    for (i = 2; i <= m; i++) { t = v[i] + 0; for (j = i - 1; j >= 1 && v[j] + 0 > t; j--) v[j + 1] = v[j]; v[j + 1] = t }
    if (m == 0) return "nan"
    return (m % 2) ? v[(m + 1) / 2] : (v[m / 2] + v[m / 2 + 1]) / 2
  }
  { key = $1 "\t" $2 "\t" $3
    if (!(key in seen)) { seen[key] = 1; order[++k] = key; z[key] = $9; w[key] = $10; st[key] = $11; ev[key] = $12; note[key] = $13 }
    if ($5 != "nan") { a[key] = a[key] " " $5; b[key] = b[key] " " $6; c[key] = c[key] " " $7; d[key] = d[key] " " $8; cnt[key]++ } }
  END { for (i = 1; i <= k; i++) { x = order[i]
          printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", x, median(a[x]), median(b[x]), median(c[x]), median(d[x]),
                 z[x], w[x], st[x], ev[x], (cnt[x] + 0) " " note[x] } }' "$results" >"$medians"

cpu_model=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
lammps_version=$( (lmp -h 2>/dev/null || true) | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - \(.*\)$/\1/p' | head -n 1)
lammps_pkg=$(dpkg-query -W -f '${Version}' lammps 2>/dev/null || echo '?')
commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?')
dirty=$( (git -C "$root" status --porcelain --untracked-files=no 2>/dev/null || true) | wc -l)
params=$( (ls "$work"/n*/linear-*/lammps/scene.params "$work"/n*/*/full/scene.params 2>/dev/null || true) | head -n 1)
p() { [ -n "$params" ] && sed -n "s/^$1=//p" "$params"; }

{
  echo "# Dense-packing benchmark: fracviz and LAMMPS"
  echo
  echo "<!-- generated by bench/dense.sh; edit bench/README.md, not this file -->"
  echo "Produced by \`$invocation\` on $(date -u +%Y-%m-%d), $cpu_model, $cores cores, load average"
  echo "$load_start at the start and $load_end at the end. $("$fracviz" --version 2>/dev/null | head -n 1) at $commit"
  echo "($([ "$dirty" -eq 0 ] && echo "clean tree" || echo "$dirty files modified in the tree")), Release, $build_dir;"
  echo "LAMMPS ${lammps_version:-?} (Debian lammps $lammps_pkg), \`lmp\` run directly: 1 MPI rank, OMP_NUM_THREADS=1."
  [ "$quick" = 1 ] && echo "**Quick mode**: one small size, few steps, one repeat; not a measurement to quote."
  if [ "$quick" = 0 ] && { [ "$n_list" != "20 40 60" ] || [ "$fracviz_n" != "$n_list" ] || [ "$fracviz_steps" != "$steps" ]; }; then
    echo "**Not the issue's full run** (N = 8,000, 64,000, 216,000 for both codes at the same step count): sizes"
    echo "n = $n_list for LAMMPS, n = $fracviz_n for fracviz, $steps and $fracviz_steps steps."
  fi
  echo
  echo "Scene (bench/dense_scene.cpp, details in bench/README.md): n^3 spheres d = $(p diameter) m, $(p density) kg/m^3,"
  echo "on a cubic lattice of spacing $(printf '%.8g' "$(p spacing)") m in a box of 6 walls of side n x spacing, gravity -9.81 z,"
  echo "random initial velocities up to $(p jitter) m/s per component (seed $(p seed)); k = $(p k) N/m, c = $(p c) N s/m"
  echo "(sphere-sphere and sphere-wall), dt = $(p dt) s: collision time $(printf '%.3g' "$(p tc_pair)") s = $(printf '%.0f' "$(p steps_per_collision_pair)") steps for a pair,"
  echo "$(printf '%.3g' "$(p tc_wall)") s = $(printf '%.0f' "$(p steps_per_collision_wall)") steps on a wall, pair restitution $(printf '%.2f' "$(p restitution_pair)") (unclipped closed form)."
  echo "LAMMPS: gamma_n = c/m_eff = $(printf '%.6g' "$(p gamma_n_pair)") 1/s (pairs), $(printf '%.6g' "$(p gamma_n_wall)") 1/s (walls); pair granular: hooke, damping velocity, eta_n0 = c;"
  echo "both with limit_damping (R >= 0 as fracviz's linear law). Friction on: mu = $(p mu), LAMMPS kt = 2/7 kn, gamma_t = gamma_n/2;"
  echo "fracviz's friction is its own torsion-sliding/rolling law (docs/physics.md), not a tangential spring: the"
  echo "friction-on rows compare costs of different friction models, not of one model."
  echo "Fractional: k = $(p k), c = $(printf '%.6g' "$(p fractional_c)") N s/m (= sqrt(k m/2): the linear law's time scale), a = $(p a); fracviz only."
  echo
  echo "Timing: LAMMPS from its own \"Loop time\" (the run alone, setup excluded); fracviz from GNU time over a"
  echo "$fracviz_steps-step run minus a 1-step run of the same scene (reading, building, time-step trial and writing"
  echo "excluded), divided by (steps - 1). ns/particle-step = time / (N x steps). \"cpu\" scales LAMMPS' loop time by its"
  echo "reported CPU use and takes user + system time for fracviz: on a shared machine it is the steadier number."
  echo "Peak RSS: GNU time's maximum resident set size of the whole process. Contacts at the end: pairs in contact"
  echo "per sphere (twice the pair contacts / N: fracviz's collisions still going, LAMMPS' compute contact/atom) and"
  echo "sphere-wall contacts (fracviz: wall collisions going; LAMMPS: spheres closer to a wall than their radius)."
  echo "Medians over the repeats that ran (count in the last column)."
  [ "$fracviz_steps" != "$steps" ] && echo "**fracviz ran $fracviz_steps steps, LAMMPS $steps**: the same scene, not the same stretch of its settling."
  echo
  echo "| N | case | code | ns/particle-step (wall) | (cpu) | fracviz / this | peak RSS (MB) | setup (s) | pair contacts per sphere | wall contacts | steps | fracviz engine steps / events | runs |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  awk -F'\t' '
    { key = $1 "\t" $2; if ($3 == "fracviz") fr[key] = $4; row[NR] = $0 }
    END { for (i = 1; i <= NR; i++) { split(row[i], f, "\t"); key = f[1] "\t" f[2]
            ratio = (f[3] != "fracviz" && (key in fr) && fr[key] != "nan" && f[4] != "nan" && f[4] > 0) ? sprintf("%.3g", fr[key] / f[4]) : ""
            rss = (f[6] == "nan") ? "" : sprintf("%.0f", f[6] / 1024)
            ns = (f[4] == "nan") ? "n/a" : sprintf("%.4g", f[4]); cpu = (f[5] == "nan") ? "" : sprintf("%.4g", f[5])
            setup = (f[7] == "nan") ? "" : sprintf("%.3g", f[7])
            printf "| %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", f[1] * f[1] * f[1], f[2], f[3], ns, cpu,
                   ratio, rss, setup, (f[8] == "nan" ? "" : f[8]), (f[9] == "nan" ? "" : f[9]), (f[10] == "nan" ? "" : f[10]), f[11], f[12] } }' "$medians"
  echo
  echo "Cost per particle-step as N grows (wall-clock ns, medians):"
  echo
  echo "| code | case |$(for n in $n_list; do printf ' N = %d |' $((n * n * n)); done)"
  echo "|---|---|$(for n in $n_list; do printf -- '---|'; done)"
  awk -F'\t' -v nl="$n_list" '
    $3 !~ /@/ { key = $3 "\t" $2; if (!(key in seen)) { seen[key] = 1; order[++k] = key }; v[key "\t" $1] = $4 }
    END { m = split(nl, ns, " ")
          for (i = 1; i <= k; i++) { split(order[i], f, "\t"); line = "| " f[1] " | " f[2] " |"
            for (j = 1; j <= m; j++) { x = order[i] "\t" ns[j]; line = line " " ((x in v && v[x] != "nan") ? sprintf("%.4g", v[x]) : "") " |" }
            print line } }' "$medians"
  echo
  echo "Fractional memory, the same scene (fracviz, wall-clock ns per particle-step):"
  echo
  echo "| N | exact | fast | exact / fast |"
  echo "|---|---|---|---|"
  awk -F'\t' '$3 == "fracviz" && $2 ~ /^fractional-/ { v[$1 "\t" $2] = $4; if (!($1 in s)) { s[$1] = 1; o[++k] = $1 } }
    END { for (i = 1; i <= k; i++) { e = v[o[i] "\tfractional-exact"]; f = v[o[i] "\tfractional-fast"]
            printf "| %d | %s | %s | %s |\n", o[i] ^ 3, (e == "" || e == "nan") ? "n/a" : sprintf("%.4g", e),
                   (f == "" || f == "nan") ? "n/a" : sprintf("%.4g", f),
                   (e != "" && f != "" && e != "nan" && f != "nan" && f > 0) ? sprintf("%.3g", e / f) : "" } }' "$medians"
  echo
  echo "Notes from the runs (last column \"runs\": repeats measured, then any note):"
  echo
  awk -F'\t' '$13 != "-" && $13 != "" { printf "- N = %d, %s, %s: %s\n", $1 ^ 3, $2, $3, $13 }' "$results" | sort -u
  echo
  echo "Commands (per case directory; scene files written by \`$generator\`):"
  echo
  echo '```'
  echo "fracviz_dense_scene --n N --law linear|fractional --friction off|on --steps S [--memory exact|fast] --out DIR/scene"
  echo "/usr/bin/time -f '%e %U %S %M' $fracviz scene.json -o OUT --force --no-figures      # at S and at 1 step"
  echo "cd lammps && OMP_NUM_THREADS=1 /usr/bin/time -f '%e %U %S %M' lmp -nocite -in scene.hooke.lmp -log LOG -screen none"
  echo "cd lammps && OMP_NUM_THREADS=1 /usr/bin/time -f '%e %U %S %M' lmp -nocite -in scene.granular.lmp -log LOG -screen none"
  echo '```'
  lmpfile=$( (ls "$work"/n*/linear-*/lammps/scene.hooke.lmp 2>/dev/null || true) | head -n 1)
  if [ -n "$lmpfile" ]; then
    echo
    echo "The LAMMPS inputs of the first case, gran/hooke/history and pair granular (friction $(sed -n 's/^friction=//p' "${lmpfile%.hooke.lmp}.params")):"
    echo
    echo '```'
    grep -E '^(pair_style|pair_coeff|fix|neighbor|neigh_modify|timestep|run) ' "$lmpfile"
    echo "# pair granular:"
    grep -E '^(pair_style|pair_coeff|fix +wallx) ' "${lmpfile%.hooke.lmp}.granular.lmp"
    echo '```'
  fi
  echo
  echo "Raw rows (n case code repeat ns_wall ns_cpu rss_kb setup_s pair_per_sphere wall_contacts steps engine_steps/events note):"
  echo
  echo '```'
  cat "$results"
  echo '```'
} >"$report"
echo "wrote $report"
exit 0
}
