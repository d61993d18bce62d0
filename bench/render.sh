#!/bin/sh
# Drawing speed: how long each of the paper's figures takes to draw off-screen
# (OSMesa, llvmpipe) from results already on disk, and a 100-frame sequence at two sizes.
# Builds Release, runs the paper scenes once, then draws REPEATS times (fracviz --draw-only,
# whose per-figure lines give the time of each figure) and writes bench/RENDER_REPORT.md
# with the medians. Usage: bench/render.sh [REPEATS]   (default 5)
set -eu
cd "$(dirname "$0")/.."
repeats=${1:-5}
scripts/build.sh release >/dev/null
fracviz=build/release/app/fracviz
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unset DISPLAY

echo "running the paper scenes once (results to draw from) ..."
$fracviz scenes/two_particle.json -o "$work/two_particle" --quiet --no-figures
$fracviz scenes/five_particle.json -o "$work/five_particle" --quiet --no-figures
$fracviz scenes/column.json -o "$work/column" --quiet --no-figures
$fracviz bench/scenes/frames100.json -o "$work/frames100" --quiet --no-figures

png_size() {  # the width x height of a PNG, from its IHDR chunk (bytes 16-23, big-endian)
  od -An -tu1 -j16 -N8 "$1" | awk '{ printf "%dx%d", (($1 * 256 + $2) * 256 + $3) * 256 + $4, (($5 * 256 + $6) * 256 + $7) * 256 + $8 }'
}
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

: >"$work/figures.txt"
for i in $(seq "$repeats"); do
  for scene in two_particle five_particle column; do
    $fracviz "scenes/$scene.json" -o "$work/$scene" --draw-only | sed -n 's|^figures/\(.*\)\.png drawn in \([0-9.]*\) s$|\1 \2|p' >>"$work/figures.txt"
  done
done

frames() {  # frames SIZE -> median seconds for the 100 frames
  for i in $(seq "$repeats"); do
    $fracviz bench/scenes/frames100.json -o "$work/frames100" --draw-only --no-figures --frames --frame-size "$1" 2>/dev/null |
      sed -n 's|^base/frames: 100 PNG frames drawn in \([0-9.]*\) s$|\1|p'
  done | median
}
frames_720=$(frames 1280x720)
frames_360=$(frames 640x360)

cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
{
  echo "# Rendering benchmark"
  echo
  echo "Produced by \`bench/render.sh $repeats\` on $(date -u +%Y-%m-%d), $cpu, $(nproc) cores,"
  echo "Release build, OSMesa $(dpkg-query -W -f '${Version}' libosmesa6 2>/dev/null || echo '?') (llvmpipe), VTK 9.1, DISPLAY unset."
  echo "Each figure is drawn by \`fracviz SCENE --draw-only\` from the results of one run of the scene"
  echo "(reading the CSV files, building the charts, rendering, writing PNG and CSV); medians of $repeats repeats."
  echo
  echo "| figure | size (px) | median time (s) |"
  echo "|---|---|---|"
  for name in $(cut -d' ' -f1 "$work/figures.txt" | sort -u); do
    size=$(png_size "$(ls "$work"/*/figures/"$name".png | head -n 1)")
    t=$(awk -v n="$name" '$1 == n { print $2 }' "$work/figures.txt" | median)
    echo "| $name | $size | $t |"
  done
  echo
  echo "Frame sequence: \`fracviz bench/scenes/frames100.json --draw-only --no-figures --frames --frame-size WxH\`,"
  echo "100 frames of 12 spheres in a box (spheres coloured by speed, walls, time label), one OSMesa context"
  echo "for the whole sequence; medians of $repeats repeats."
  echo
  echo "| frames | size (px) | median time (s) | per frame (ms) |"
  echo "|---|---|---|---|"
  echo "| 100 | 1280x720 | $frames_720 | $(awk -v t="$frames_720" 'BEGIN { printf "%.1f", t * 10 }') |"
  echo "| 100 | 640x360 | $frames_360 | $(awk -v t="$frames_360" 'BEGIN { printf "%.1f", t * 10 }') |"
} >bench/RENDER_REPORT.md
cat bench/RENDER_REPORT.md
