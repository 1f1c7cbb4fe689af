#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs a cast, prints where the outputs are.
# usage: launch_free_scripts/cast.sh [scenario] [--out DIR] [--threads N]
#   scenario: a name from launch_free_scripts/scenarios/ (quick, c1, c2, c3) or a YAML path.
#   Default: quick (a small cast that finishes in about a minute here); c1 is the full 150 mm
#   cube of the paper's C1 mix.
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
scenario=quick
out=""
threads=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --threads) threads=(--threads "$2"); shift 2 ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) scenario="$1"; shift ;;
  esac
done
file="$scenario"
[[ -f "$file" ]] || file="$SFRSCC_SRC/launch_free_scripts/scenarios/$scenario.yaml"
[[ -f "$file" ]] || { echo "cast.sh: no scenario '$scenario' (file or name in launch_free_scripts/scenarios/)" >&2; exit 2; }
[[ -n "$out" ]] || out="$SFRSCC_SRC/out/$(basename "$file" .yaml)"
ensure_deps
build_tree "$SFRSCC_BUILD"
ros_env
"$SFRSCC_BUILD/devel/lib/sfrscc_dem/sfrscc_cast" --scenario "$file" --out "$out" "${threads[@]}"
echo "outputs: $out"
