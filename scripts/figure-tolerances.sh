#!/usr/bin/env bash
# Measures how much each figure under regression changes when another OpenGL rasterizer draws it,
# and writes tests/baselines/tolerances.txt from that (tests/baselines/README.md, "Tolerances").
#
# Usage: scripts/figure-tolerances.sh [--dry-run] [SCENE=OUTPUT_DIR ...]
#   SCENE=OUTPUT_DIR  a scene and the folder a run of it drew its figures into; default: the
#                     figure fixtures under build/release/tests/figures_out (ctest -R "figures: run")
#   --dry-run         print the measurements and tolerances, write nothing
# Each OUTPUT_DIR is copied, its figures are drawn again from its results by Mesa's softpipe
# (GALLIUM_DRIVER=softpipe: Mesa's reference rasterizer, which anti-aliases and rasterizes lines
# and triangles differently from llvmpipe, the one fracviz's figures are drawn with), and each is
# compared with its baseline. A figure's tolerance is twice what was measured (one other renderer
# is one sample of how far another machine's may be), at least 2 bits of hash and a pixel
# difference of 1e-5 (less than one thumbnail pixel changing by a sixth of the grey range).
# Exit: 0 done, 1 a measurement failed, 2 bad usage.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
fracviz="${FRACVIZ:-$root/build/release/app/fracviz}"
check="${FIGURE_CHECK:-$root/build/release/tests/figure_check}"
baselines="$root/tests/baselines"
out="$root/build/release/tests/figures_out"

dry=0
pairs=()
for arg in "$@"; do
  case "$arg" in
    --dry-run) dry=1 ;;
    -h|--help) sed -n '3,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *=*) pairs+=("$arg") ;;
    *) echo "figure-tolerances: expected SCENE=OUTPUT_DIR, got $arg" >&2; exit 2 ;;
  esac
done
if ((${#pairs[@]} == 0)); then
  pairs=("$root/scenes/two_particle.json=$out/two_particle" "$root/scenes/five_particle.json=$out/five_particle"
         "$root/scenes/box3d.json=$out/box3d" "$root/tests/scenes/column_small.json=$out/column_small")
fi
for tool in "$fracviz" "$check"; do
  [[ -x "$tool" ]] || { echo "figure-tolerances: $tool is not built (cmake --build --preset release)" >&2; exit 2; }
done

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
lines=()
for pair in "${pairs[@]}"; do
  scene="${pair%%=*}" dir="${pair#*=}"
  [[ -d "$dir/figures" ]] || { echo "figure-tolerances: $dir has no figures/ (run the scene first)" >&2; exit 2; }
  copy="$work/$(basename "$dir")"
  cp -a "$dir" "$copy"
  GALLIUM_DRIVER=softpipe "$fracviz" "$scene" -o "$copy" --draw-only --quiet >/dev/null ||
    { echo "figure-tolerances: drawing $scene with softpipe failed" >&2; exit 1; }
  for png in "$copy"/figures/*.png; do
    name="$(basename "$png" .png)"
    [[ -f "$baselines/$name.png" ]] || continue
    numbers="$("$check" compare "$baselines/$name.png" "$png" --max-hash 64 --max-diff 1)" ||
      { echo "figure-tolerances: cannot compare $name" >&2; exit 1; }
    distance="$(sed -n 's/^hash distance *//p' <<<"$numbers")"
    difference="$(sed -n 's/^pixel difference *//p' <<<"$numbers")"
    lines+=("$(awk -v n="$name" -v h="$distance" -v d="$difference" 'BEGIN {
      maxHash = 2 * h; if (maxHash < 2) maxHash = 2
      maxDiff = 2 * d; if (maxDiff < 1e-5) maxDiff = 1e-5
      printf "%s %d %.2g  softpipe: hash %d, pixel %.6f\n", n, maxHash, maxDiff, h, d }')")
  done
done

{
  echo "# name max_hash max_diff  what Mesa's softpipe rasterizer changed: written by scripts/figure-tolerances.sh"
  printf '%s\n' "${lines[@]}" | sort
} >"$work/tolerances.txt"
if ((dry)); then cat "$work/tolerances.txt"; exit 0; fi
cp "$work/tolerances.txt" "$baselines/tolerances.txt"
cat "$baselines/tolerances.txt"
