#!/usr/bin/env bash
# Makes docs/gallery.md and its pictures docs/gallery/*.png: for each scene (the paper's four, a
# fall of 50 spheres onto a plane, a dense packing) the command that draws one picture of it, run,
# and that picture copied. The runs go to a temporary folder, removed at the end.
#
# Usage: scripts/gallery.sh [--keep DIR]
#   --keep DIR   run into DIR (new or empty) and keep the runs there
# Needs the release build (scripts/build.sh); takes a few minutes (the column study is the longest).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/release"
[[ -x "$bin/app/fracviz" && -x "$bin/bench/fracviz_dense_scene" ]] ||
  { echo "gallery: build first (scripts/build.sh)" >&2; exit 2; }

work=""
if [[ "${1:-}" == "--keep" ]]; then
  [[ -n "${2:-}" ]] || { echo "gallery: --keep needs a folder" >&2; exit 2; }
  work="$2"
  mkdir -p "$work"
  [[ -z "$(ls -A "$work")" ]] || { echo "gallery: $work is not empty" >&2; exit 2; }
else
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
fi
pictures="$root/docs/gallery"
mkdir -p "$pictures"

# entry NAME TITLE SCENE PICTURE COMMAND...: runs COMMAND (words; `fracviz` and
# `fracviz_dense_scene` stand for the built programs) in $work and copies PICTURE (relative to
# $work; "last" in place of a frame number: the last frame drawn) to docs/gallery/NAME.png.
entries=()
entry() {
  local name="$1" title="$2" scene="$3" picture="$4"
  shift 4
  local shown=("$@") run=()
  for word in "$@"; do
    case "$word" in
      fracviz) run+=("$bin/app/fracviz") ;;
      fracviz_dense_scene) run+=("$bin/bench/fracviz_dense_scene") ;;
      scenes/*) run+=("$root/$word") ;;
      *) run+=("$word") ;;
    esac
  done
  echo "gallery: $name: ${shown[*]}"
  # A command of two programs is written `A ... && B ...`: run each part in turn.
  local part=()
  for word in "${run[@]}" "&&"; do
    if [[ "$word" == "&&" ]]; then
      (cd "$work" && "${part[@]}") >/dev/null || { echo "gallery: $name: ${part[*]} failed" >&2; exit 1; }
      part=()
    else
      part+=("$word")
    fi
  done
  local file="$work/$picture"
  if [[ "$picture" == *frame_last.png ]]; then
    file="$(ls "$(dirname "$file")"/frame_*.png | sort | tail -1)"
  fi
  [[ -f "$file" ]] || { echo "gallery: $name: $picture was not drawn" >&2; exit 1; }
  cp "$file" "$pictures/$name.png"
  local description=""
  [[ -n "$scene" ]] && description="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["description"])' "$root/$scene")"
  local drawn="\`$picture\`"
  [[ "$picture" == *frame_last.png ]] && drawn="the last of \`${picture/frame_last/frame_NNNNNN}\`"
  entries+=("$name|$title|${shown[*]}|$drawn|$description")
}

entry two_particle "Two spheres head on: Table 1's five laws" scenes/two_particle.json \
  output/two_particle/figures/fig4_laws.png fracviz scenes/two_particle.json
entry column "A column of spheres thrown onto a plate: energy lost against np (Fig. 5)" scenes/column.json \
  output/column/figures/fig5_column.png fracviz scenes/column.json
entry five_particle "Five spheres in 3D: the trajectories (Fig. 6)" scenes/five_particle.json \
  output/five_particle/figures/fig6_trajectories.png fracviz scenes/five_particle.json
entry box3d "Twelve spheres in a closed box under gravity" scenes/box3d.json \
  output/box3d/base/frames/frame_last.png fracviz scenes/box3d.json --frames --frame-size 800x450
entry fall_onto_plane "Fifty spheres falling onto a plane" scenes/fall_onto_plane.json \
  output/fall_onto_plane/base/frames/frame_last.png fracviz scenes/fall_onto_plane.json --frames --frame-size 800x450
entry dense_packing "A dense packing: 1000 spheres in a box, fractional law with friction" "" \
  output/dense/base/frames/frame_last.png \
  fracviz_dense_scene --out dense --n 10 --law fractional --friction on --engine packing --steps 20000 --dt 2e-6 --frames 100 \
  "&&" fracviz dense.json -o output/dense --frames --frame-size 800x450

{
  echo "# Gallery"
  echo
  echo "What each scene looks like, and the one command that makes the picture (from the repository's"
  echo "folder, with the built \`fracviz\` on the PATH: \`export PATH=\$PWD/build/release/app:\$PWD/build/release/bench:\$PATH\`)."
  echo "Written by \`scripts/gallery.sh\`, which runs every command below; do not edit by hand."
  for line in "${entries[@]}"; do
    IFS='|' read -r name title command drawn description <<<"$line"
    echo
    echo "## $title"
    echo
    [[ -n "$description" ]] && { echo "$description"; echo; }
    echo '```sh'
    echo "$command"
    echo '```'
    echo
    echo "$drawn:"
    echo
    echo "![$title](gallery/$name.png)"
  done
} >"$root/docs/gallery.md"
echo "gallery: docs/gallery.md and docs/gallery/ written"
