#!/usr/bin/env bash
# pair_style fractional against gran/hooke/history, side by side in one LAMMPS (fracviz-lammps) on
# the same dense packing (bench/dense_scene.cpp: n^3 spheres settling in a box of 6 walls under
# gravity), on 1 and 2 MPI ranks. Five cases per n:
#   hooke                gran/hooke/history + fix wall/gran, friction off, the input fracviz_dense_scene writes
#   linear               fracviz export-lammps of the same scene with the linear law (pair_style fractional)
#   fractional           the same with the fractional law (a = 0.3197, fast memory)
#   hooke-friction       gran/hooke/history with its friction (mu = 0.5, its tangential spring)
#   fractional-friction  the fractional law with the paper's friction (mu_s = 0.5, no rolling resistance)
# --large N adds one run of the fractional-friction case with N^3 spheres, 200 steps on 2 ranks.
# Usage: bench/lammps_styles.sh [--n "20 40"] [--steps S] [--repeats R] [--large N] [--build DIR] [--work DIR]
# Writes WORK/results.tsv and bench/LAMMPS_REPORT.md (generated: do not edit).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
sizes="20 40"
steps=1000
repeats=3
large=""
build=build/release
work=$(mktemp -d /tmp/fracviz-lammps-bench-XXXXXX)
while [ $# -gt 0 ]; do
  case "$1" in
    --n) sizes=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --large) large=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --work) work=$2; mkdir -p "$work"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "lammps_styles.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
lmp=$root/$build/lammps/fracviz-lammps
fracviz=$root/$build/app/fracviz
scene=$root/$build/bench/fracviz_dense_scene
for tool in "$lmp" "$fracviz" "$scene"; do
  [ -x "$tool" ] || { echo "lammps_styles.sh: $tool is not built (scripts/build.sh release)" >&2; exit 1; }
done
[ -x /usr/bin/time ] || { echo "lammps_styles.sh: needs GNU time (Debian: time)" >&2; exit 1; }
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
export OMP_NUM_THREADS=1

results=$work/results.tsv
echo -e "n\tcase\tranks\trepeat\tatoms\tsteps\tloop_s\tns_per_atom_step\trss_max_kb" >"$results"

# run DIR INPUT CASE N RANKS REPEAT: the loop time from LAMMPS's log, the largest rank's peak RSS.
run() {
  local dir=$1 input=$2 case=$3 n=$4 ranks=$5 rep=$6
  rm -f "$dir/collisions.csv"
  (cd "$dir" && "${mpi[@]}" -np "$ranks" /usr/bin/time -f 'rss %M' -a -o "rss_$ranks.txt" "$lmp" -nocite -in "$input" \
     -log "log_$ranks.lammps" -screen none)
  local loop atoms
  read -r loop atoms < <(sed -n 's/^Loop time of \([0-9.e+-]*\) on [0-9]* procs for [0-9]* steps with \([0-9]*\) atoms.*/\1 \2/p' \
    "$dir/log_$ranks.lammps" | head -n 1)
  local rss
  rss=$(awk '$1 == "rss" && $2 > m { m = $2 } END { print m }' "$dir/rss_$ranks.txt")
  rm -f "$dir/rss_$ranks.txt"
  local count
  count=$(sed -n 's/^Loop time of [0-9.e+-]* on [0-9]* procs for \([0-9]*\) steps.*/\1/p' "$dir/log_$ranks.lammps" | head -n 1)
  awk -v n="$n" -v c="$case" -v r="$ranks" -v k="$rep" -v a="$atoms" -v s="$count" -v l="$loop" -v m="$rss" \
    'BEGIN { printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%.1f\t%s\n", n, c, r, k, a, s, l, l * 1e9 / (a * s), m }' >>"$results"
}

# prepare N STEPS: the three inputs of the n^3 packing in WORK/nN (the exported ones without their
# dump and collision log: the hooke input writes neither).
prepare() {
  local n=$1 count=$2 dir=$work/n$1
  mkdir -p "$dir/hooke" "$dir/hooke-friction"
  "$scene" --out "$dir/hooke/scene" --n "$n" --law linear --friction off --steps "$count" --engine packing >/dev/null
  "$scene" --out "$dir/hooke-friction/scene" --n "$n" --law linear --friction on --steps "$count" --engine packing >/dev/null
  for case in linear fractional fractional-friction; do
    local law=${case%-friction} friction=off memory=()
    [ "$case" != "$law" ] && friction=on
    [ "$law" = fractional ] && memory=(--memory fast)
    "$scene" --out "$dir/$case.scene" --n "$n" --law "$law" "${memory[@]}" --friction "$friction" --steps "$count" \
      --engine packing >/dev/null
    rm -rf "${dir:?}/$case"
    "$fracviz" export-lammps "$dir/$case.scene.json" -o "$dir/$case" >/dev/null
    sed -i -e '/^dump/d' -e '/^pair_style/s/ log collisions.csv//' "$dir/$case/in.lmp"
  done
}

for n in $sizes; do
  prepare "$n" "$steps"
  for rep in $(seq 1 "$repeats"); do
    for ranks in 1 2; do
      for case in hooke linear fractional hooke-friction fractional-friction; do
        input=in.lmp
        [ "${case#hooke}" != "$case" ] && input=scene.hooke.lmp
        run "$work/n$n/$case" "$input" "$case" "$n" "$ranks" "$rep"
      done
    done
  done
done
if [ -n "$large" ]; then
  prepare "$large" 200
  steps=200 run "$work/n$large/fractional-friction" in.lmp fractional-friction-large "$large" 2 1
fi

# The report: medians over the repeats.
report=$root/bench/LAMMPS_REPORT.md
{
  echo "# pair_style fractional against gran/hooke/history (generated by bench/lammps_styles.sh)"
  echo
  echo "fracviz-lammps (Debian's LAMMPS $(dpkg-query -W -f='${Version}' liblammps0 2>/dev/null || echo '?')) runs all five cases,"
  echo "$repeats repeats, $steps steps of bench/dense_scene.cpp's packing (6 walls, gravity), OMP_NUM_THREADS=1."
  echo "ns/atom-step: LAMMPS's loop time / (atoms x steps), medians. \"/ hooke\": against hooke, or hooke-friction for the"
  echo "friction cases (each code its own friction: not the same physics, bench/README.md). RSS: the largest rank's peak (GNU time)."
  echo "Reading: docs/performance.md, \"fracviz-lammps\"."
  echo
  echo "| atoms | case | ranks | ns/atom-step | / hooke at the same ranks | 1 rank / 2 ranks | peak RSS per rank (MB) |"
  echo "|---|---|---|---|---|---|---|"
  awk -F'\t' 'NR > 1 && $2 !~ /-large$/ { key = $1 "|" $2 "|" $3; v[key] = v[key] " " $8; rss[key] = $9; atoms[$1] = $5 }
    function median(list,   a, k, m, t, i, j) {
      m = split(list, a, " ")
      for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
      return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2
    }
    END {
      split("hooke linear fractional hooke-friction fractional-friction", cases, " ")
      for (n in atoms) for (c = 1; c <= 5; c++) for (r = 1; r <= 2; r++) {
        key = n "|" cases[c] "|" r
        if (!(key in v)) continue
        med = median(v[key]); base = median(v[n (cases[c] ~ /friction/ ? "|hooke-friction|" : "|hooke|") r])
        one = median(v[n "|" cases[c] "|1"]); two = median(v[n "|" cases[c] "|2"])
        printf "%d\t%d\t%d\t| %d | %s | %d | %.1f | %.2f | %s | %.0f |\n", atoms[n], c, r, atoms[n], cases[c], r, med,
               med / base, r == 2 ? sprintf("%.2f", one / two) : "", rss[key] / 1024
      }
    }' "$results" | sort -t$'\t' -k1,1n -k2,2n -k3,3n | cut -f4
  if grep -q fractional-friction-large "$results"; then
    echo
    echo "The large packing, fractional law with friction, 2 ranks, one run:"
    echo
    echo "| atoms | steps | ns/atom-step | peak RSS per rank (MB) |"
    echo "|---|---|---|---|"
    awk -F'\t' '$2 == "fractional-friction-large" { printf "| %d | %d | %.1f | %.0f |\n", $5, $6, $8, $9 / 1024 }' "$results"
  fi
} >"$report"
echo "lammps_styles.sh: $results, $report"
