#!/usr/bin/env bash
# Runs one cast live over ROS: sfrscc_dem_node on a private rosmaster (a free loopback port and a
# ROS_HOME of its own) unless ROS_MASTER_URI already answers, optionally records the node's
# topics to a bag, waits for the cast to end, and stops every process it started, by PID.
# usage: launch_free_scripts/ros_cast.sh [scenario] [--record] [--out DIR] [--image-period S]
#   scenario: a YAML file or the name of one in launch_free_scripts/scenarios (default quick)
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="quick" out="" record=0 image_period="0.05"
usage() { echo "usage: $0 [scenario] [--record] [--out DIR] [--image-period S]" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --record) record=1; shift ;;
    --out) [[ $# -ge 2 ]] || usage; out="$2"; shift 2 ;;
    --image-period) [[ $# -ge 2 ]] || usage; image_period="$2"; shift 2 ;;
    -h|--help) usage ;;
    -*) usage ;;
    *) scenario="$1"; shift ;;
  esac
done
if [[ -f "$scenario" ]]; then scenario_file="$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")"
elif [[ -f "$SFRSCC_SRC/launch_free_scripts/scenarios/$scenario.yaml" ]]; then
  scenario_file="$SFRSCC_SRC/launch_free_scripts/scenarios/$scenario.yaml"
else sfrscc_log "no scenario '$scenario' (a file, or one of: $(cd "$SFRSCC_SRC/launch_free_scripts/scenarios" && ls ./*.yaml | sed 's|./||;s|\.yaml||' | tr '\n' ' '))"; exit 2; fi
name="$(basename "$scenario_file" .yaml)"
[[ -n "$out" ]] || out="$SFRSCC_SRC/out/ros_$name"
mkdir -p "$out"; out="$(cd "$out" && pwd)"

ensure_deps
build_tree "$SFRSCC_BUILD"
ros_env
node_exe="$SFRSCC_BUILD/devel/lib/sfrscc_dem/sfrscc_dem_node"
[[ -x "$node_exe" ]] || { sfrscc_log "no $node_exe (built with SFRSCC_WITH_ROS=ON?)"; exit 1; }

master_pid="" node_pid="" rec_pid="" ros_home=""
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [[ -n "$node_pid" ]] && kill -0 "$node_pid" 2>/dev/null; then
    kill -INT "$node_pid" 2>/dev/null || true   # the node writes its restart state and "done"
    for _ in $(seq 150); do kill -0 "$node_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$node_pid" 2>/dev/null || true
  fi
  [[ -n "$node_pid" ]] && wait "$node_pid" 2>/dev/null || true
  if [[ -n "$rec_pid" ]] && kill -0 "$rec_pid" 2>/dev/null; then
    kill -INT "$rec_pid" 2>/dev/null || true    # SIGINT closes the bag
    for _ in $(seq 100); do kill -0 "$rec_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$rec_pid" 2>/dev/null || true
  fi
  [[ -n "$rec_pid" ]] && wait "$rec_pid" 2>/dev/null || true
  if [[ -n "$master_pid" ]]; then
    kill -TERM "$master_pid" 2>/dev/null || true
    wait "$master_pid" 2>/dev/null || true
  fi
  [[ -n "$ros_home" ]] && rm -rf "$ros_home"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

master_answers() {
  timeout 3 /usr/bin/python3 -c 'import os, xmlrpc.client; xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).getPid("/sfrscc_probe")' >/dev/null 2>&1
}
ros_home="$(mktemp -d "${TMPDIR:-/tmp}/sfrscc_ros_home.XXXXXX")"
export ROS_HOME="$ros_home"
if [[ -n "${ROS_MASTER_URI:-}" ]] && master_answers; then
  sfrscc_log "using the running master $ROS_MASTER_URI"
else
  port="$(free_port)"
  export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1
  /usr/bin/python3 /usr/bin/rosmaster --core -p "$port" >"$ros_home/rosmaster.log" 2>&1 &
  master_pid=$!
  for _ in $(seq 100); do master_answers && break; sleep 0.1; done
  master_answers || { sfrscc_log "rosmaster did not start (log: $ros_home/rosmaster.log)"; cat "$ros_home/rosmaster.log" >&2; exit 1; }
  sfrscc_log "private master $ROS_MASTER_URI (pid $master_pid)"
fi

ns="/sfrscc_dem_node"
if [[ $record -eq 1 ]]; then
  rm -f "$out/cast.bag" "$out/cast.bag.active"
  /usr/lib/rosbag/record -O "$out/cast.bag" /clock "$ns/status" "$ns/orientation" "$ns/fibres/poses" \
    "$ns/fibres/states" "$ns/markers" "$ns/concrete" "$ns/image/top" "$ns/image/side" "$ns/image/fibres" \
    >"$out/record.log" 2>&1 &
  rec_pid=$!
  sleep 1
fi

"$node_exe" __name:=sfrscc_dem_node _scenario:="$scenario_file" _output_dir:="$out" \
  _publish_clock:=true _image_period:="$image_period" &
node_pid=$!
sfrscc_log "sfrscc_dem_node pid $node_pid; progress: launch_free_scripts/monitor.sh (ROS_MASTER_URI=$ROS_MASTER_URI)"
node_rc=0
wait "$node_pid" || node_rc=$?
node_pid=""
[[ $node_rc -eq 0 ]] || sfrscc_log "sfrscc_dem_node exited with status $node_rc"

echo "HDF5 cast file: $out/cast.h5"
ls "$out"/*.png >/dev/null 2>&1 && echo "images:         $(ls "$out"/*.png | tr '\n' ' ')"
[[ $record -eq 1 ]] && echo "bag:            $out/cast.bag (closed when this script exits)"
exit "$node_rc"
