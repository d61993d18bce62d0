#!/usr/bin/env bash
# Takes newly drawn figures as the image-regression baselines (tests/baselines/README.md).
#
# Usage: scripts/update-baselines.sh [--add] [--dry-run] [--baselines DIR] OUTPUT_DIR...
#   OUTPUT_DIR   a run's output directory: its figures are OUTPUT_DIR/figures/<name>.png
#   --add        also take figures that have no baseline yet
#   --dry-run    change nothing in the baselines: only print (and write the .diff.png pictures)
#   --baselines  the baseline folder (default tests/baselines)
# For each baseline <name>.png found among the figures (and with --add each new figure) it prints
# the old and new hash, the hash distance and the pixel difference, writes
# OUTPUT_DIR/figures/<name>.diff.png, copies the new PNG over the baseline and rewrites hashes.txt,
# and writes <name>.digest, the digest of the figure's CSV (tests/baselines/README.md).
# Baselines whose figure is not in the given directories are kept. A blank figure is never taken.
# Uses build/release/tests/figure_check (built if missing; FIGURE_CHECK=path overrides).
# Exit: 0 done, 1 some figure was refused (blank, unreadable), 2 bad usage.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

usage() { sed -n '3,9p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

add=0
dry=0
baselines="$root/tests/baselines"
outputs=()
while (($#)); do
  case "$1" in
    --add) add=1 ;;
    --dry-run) dry=1 ;;
    --baselines) (($# >= 2)) || usage; baselines="$2"; shift ;;
    -h|--help) usage ;;
    -*) echo "update-baselines: unknown option $1" >&2; usage ;;
    *) outputs+=("$1") ;;
  esac
  shift
done
((${#outputs[@]})) || { echo "update-baselines: no output directory given" >&2; usage; }

check="${FIGURE_CHECK:-$root/build/release/tests/figure_check}"
if [[ ! -x "$check" ]]; then
  echo "building figure_check (release preset)"
  (cd "$root" && cmake --preset release >/dev/null && cmake --build build/release --target figure_check >/dev/null)
fi
[[ -x "$check" ]] || { echo "update-baselines: no figure_check at $check" >&2; exit 2; }
[[ -d "$baselines" ]] || { echo "update-baselines: no baseline folder $baselines" >&2; exit 2; }

# The new figures: name -> path. A name drawn into two of the given directories is ambiguous.
declare -A figure=()
for dir in "${outputs[@]}"; do
  [[ -d "$dir/figures" ]] || { echo "update-baselines: $dir has no figures/ folder" >&2; exit 2; }
  for png in "$dir"/figures/*.png; do
    [[ -e "$png" ]] || continue
    name="$(basename "$png" .png)"
    [[ "$name" == *.diff ]] && continue  # our own difference pictures
    if [[ -n "${figure[$name]:-}" ]]; then
      echo "update-baselines: $name is in both ${figure[$name]} and $png" >&2
      exit 2
    fi
    figure[$name]="$png"
  done
done

# Baselines present: names of tests/baselines/*.png.
declare -A baseline=()
for png in "$baselines"/*.png; do
  [[ -e "$png" ]] || continue
  baseline[$(basename "$png" .png)]=1
done

# hash_of FILE -> "0x<hash> WxH picture|blank" (fails on a file figure_check cannot read)
hash_of() {
  local line
  line="$("$check" hash "$1")" || return 1
  local kind=picture
  [[ "$line" == *" (blank)" ]] && kind=blank
  echo "${line%% *} $(cut -d' ' -f2 <<<"$line") $kind"
}

refused=0
changed=0
mapfile -t names < <(printf '%s\n' "${!figure[@]}" | sort)
for name in "${names[@]}"; do
  [[ -n "$name" ]] || continue
  new="${figure[$name]}"
  old="$baselines/$name.png"
  if [[ -z "${baseline[$name]:-}" ]]; then
    if ((add == 0)); then
      echo "$name: no baseline (not under regression; --add takes it)"
      continue
    fi
    if ! info="$(hash_of "$new")"; then
      echo "$name: REFUSED, cannot read $new"; refused=1; continue
    fi
    read -r newhash newsize kind <<<"$info"
    if [[ "$kind" == blank ]]; then
      echo "$name: REFUSED, blank image $new"; refused=1; continue
    fi
    echo "$name: new baseline $newhash $newsize"
    if ((dry == 0)); then cp "$new" "$old"; baseline[$name]=1; changed=1; fi
    continue
  fi
  if ! oldinfo="$(hash_of "$old")" || ! info="$(hash_of "$new")"; then
    echo "$name: REFUSED, cannot read $old or $new"; refused=1; continue
  fi
  read -r oldhash oldsize _ <<<"$oldinfo"
  read -r newhash newsize kind <<<"$info"
  if [[ "$kind" == blank ]]; then
    echo "$name: REFUSED, blank image $new (baseline kept)"; refused=1; continue
  fi
  if [[ "$oldsize" != "$newsize" ]]; then
    echo "$name: $oldhash -> $newhash, size $oldsize -> $newsize (no difference picture)"
  else
    diffpng="${new%.png}.diff.png"
    numbers="$("$check" diff "$old" "$new" "$diffpng")" || {
      echo "$name: REFUSED, figure_check diff failed"; refused=1; continue; }
    distance="$(sed -n 's/^hash distance *//p' <<<"$numbers")"
    difference="$(sed -n 's/^pixel difference *//p' <<<"$numbers")"
    echo "$name: $oldhash -> $newhash, hash distance $distance, pixel difference $difference, $diffpng"
  fi
  if cmp -s "$old" "$new"; then
    echo "$name: unchanged"
    continue
  fi
  if ((dry == 0)); then cp "$new" "$old"; changed=1; fi
done

# The figures' data: <name>.digest from the CSV beside each new figure with a baseline (a dry run
# prints how the data differs from the digest instead).
for name in "${names[@]}"; do
  [[ -n "$name" && -n "${baseline[$name]:-}" ]] || continue
  csv="${figure[$name]%.png}.csv"
  [[ -f "$csv" ]] || { echo "$name: no $csv, digest not taken"; continue; }
  digest="$baselines/$name.digest"
  if ((dry)); then
    if [[ -f "$digest" ]]; then echo "$name data: $("$check" compare-data "$digest" "$csv" || true)"; fi
    continue
  fi
  "$check" digest "$csv" >"$digest.partial" || { echo "$name: REFUSED, cannot digest $csv"; refused=1; rm -f "$digest.partial"; continue; }
  if cmp -s "$digest.partial" "$digest"; then rm -f "$digest.partial"; else mv "$digest.partial" "$digest"; echo "$name: data digest written"; fi
done

# Every baseline without a figure in the given directories is kept as it is.
mapfile -t kept < <(printf '%s\n' "${!baseline[@]}" | sort)
for name in "${kept[@]}"; do
  if [[ -n "$name" && -z "${figure[$name]:-}" ]]; then echo "$name: not among the new figures (kept)"; fi
done

if ((dry)); then
  echo "dry run: nothing changed in $baselines"
else
  # hashes.txt from the baseline PNGs as they are now, sorted by name: written whole, then renamed.
  list="$baselines/hashes.txt"
  tmp="$list.partial"
  : >"$tmp"
  for name in "${kept[@]}"; do
    [[ -n "$name" ]] || continue
    line="$("$check" hash "$baselines/$name.png")"
    printf '%s %s\n' "$name" "${line%% *}" >>"$tmp"
  done
  mv "$tmp" "$list"
  if ((changed)); then echo "baselines updated; hashes.txt rewritten ($(wc -l <"$list") figures)"
  else echo "no baseline changed; hashes.txt rewritten ($(wc -l <"$list") figures)"; fi
fi
exit "$refused"
