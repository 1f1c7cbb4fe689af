#!/usr/bin/env bash
# Images (top.png, side.png, fibres.png) from an HDF5 cast file, via sfrscc_render; no display.
# usage: launch_free_scripts/render.sh FILE.h5 [--out DIR] [--snapshot N] [--size PX]
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
[[ $# -ge 1 && -f "$1" ]] || { echo "usage: $0 FILE.h5 [--out DIR] [--snapshot N] [--size PX]" >&2; exit 2; }
file="$1"; shift
out="$(dirname "$file")/images"
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --snapshot|--size) args+=("$1" "$2"); shift 2 ;;
    *) echo "usage: $0 FILE.h5 [--out DIR] [--snapshot N] [--size PX]" >&2; exit 2 ;;
  esac
done
ensure_deps
build_tree "$SFRSCC_BUILD"
"$SFRSCC_BUILD/devel/lib/sfrscc_dem/sfrscc_render" "$file" --out "$out" "${args[@]}"
echo "images: $out/top.png $out/side.png $out/fibres.png"
