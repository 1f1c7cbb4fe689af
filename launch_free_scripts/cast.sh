#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs a cast; prints where the outputs are.
# usage: launch_free_scripts/cast.sh [--out DIR]
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
out="$SFRSCC_SRC/out/cast"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    *) echo "usage: $0 [--out DIR]" >&2; exit 2 ;;
  esac
done
ensure_deps
build_tree "$SFRSCC_BUILD"
ros_env
"$SFRSCC_BUILD/devel/lib/sfrscc_dem/sfrscc_cast" --out "$out"
echo "outputs: $out"
