#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs one cast live over ROS and prints where
# the outputs are. sfrscc_dem_node runs on a private rosmaster (a free loopback port, a ROS_HOME
# of its own) unless ROS_MASTER_URI names a master that answers; --record records every topic of
# the node to DIR/cast.bag. Waits for the end of the cast and stops every process it started, by
# PID, also on Ctrl-C (the node then writes its restart state and the bag is closed).
# usage: launch_free_scripts/cast.sh [scenario] [--record] [--out DIR] [--threads N] [--image-period S]
#   scenario: a name from launch_free_scripts/scenarios/ (quick, c1, c2, c3) or a YAML path.
#   Default: quick (a small cast of about a minute here); c1 is the full 150 mm cube of the
#   paper's C1 mix. Default DIR: out/<scenario>. --image-period: sim s between live images (0.05).
#   SFRSCC_NO_BUILD=1 runs the build tree as it is (SFRSCC_BUILD_DIR names it), e.g. in tests.
# Without ROS: $SFRSCC_BUILD_DIR/devel/lib/sfrscc_dem/sfrscc_cast --scenario FILE --out DIR.
set -eo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="quick" out="" record=0 image_period="0.05" threads=""
usage() { sed -n 7,11p "$0" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --record) record=1; shift ;;
    --out) [[ $# -ge 2 ]] || usage; out="$2"; shift 2 ;;
    --threads) [[ $# -ge 2 ]] || usage; threads="$2"; shift 2 ;;
    --image-period) [[ $# -ge 2 ]] || usage; image_period="$2"; shift 2 ;;
    -h|--help) usage ;;
    -*) sfrscc_log "unknown option $1"; usage ;;
    *) scenario="$1"; shift ;;
  esac
done
if [[ -f "$scenario" ]]; then scenario_file="$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")"
elif [[ -f "$SFRSCC_SRC/launch_free_scripts/scenarios/$scenario.yaml" ]]; then
  scenario_file="$SFRSCC_SRC/launch_free_scripts/scenarios/$scenario.yaml"
else sfrscc_log "no scenario '$scenario' (a file, or one of: $(cd "$SFRSCC_SRC/launch_free_scripts/scenarios" && ls ./*.yaml | sed 's|./||;s|\.yaml||' | tr '\n' ' '))"; exit 2; fi
name="$(basename "$scenario_file" .yaml)"
[[ -n "$out" ]] || out="$SFRSCC_SRC/out/$name"
mkdir -p "$out"; out="$(cd "$out" && pwd)"
rm -f "$out/top.png" "$out/side.png" "$out/fibres.png"  # printed below only if this cast wrote them

prepare
ros_env
node_exe="$SFRSCC_BUILD/devel/lib/sfrscc_dem/sfrscc_dem_node"
[[ -x "$node_exe" ]] || { sfrscc_log "no $node_exe (built with SFRSCC_WITH_ROS=ON?)"; exit 1; }

# Every process this script starts, stopped in cleanup in this order: the node first (it
# publishes its last frame and "done"), then the monitor and the recorder (SIGINT closes the
# bag: the index is written and cast.bag.active renamed), the master last.
master_pid="" node_pid="" rec_pid="" monitor_pid="" ros_home="" cast_started=0 printed=0
stop_pid() {  # stop_pid PID SIGNAL WAIT_S: the signal, then SIGKILL after WAIT_S; reaped
  local pid="$1" sig="$2" wait_s="$3"
  [[ -n "$pid" ]] || return 0
  if kill -0 "$pid" 2>/dev/null; then
    kill "-$sig" "$pid" 2>/dev/null || true
    local i
    for ((i = 0; i < wait_s * 10; ++i)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  trap '' INT  # a second Ctrl-C must not cut the cleanup short
  stop_pid "$node_pid" INT 15
  stop_pid "$monitor_pid" TERM 5
  stop_pid "$rec_pid" INT 10
  stop_pid "$master_pid" TERM 5
  [[ -n "$ros_home" ]] && rm -rf "$ros_home"
  if [[ $cast_started -eq 1 && $printed -eq 0 ]]; then print_outputs "$rc"; fi
  exit "$rc"
}
print_outputs() {  # print_outputs EXIT_STATUS
  printed=1
  echo "HDF5 cast file: $out/cast.h5"
  if [[ -f "$out/cast.xdmf" ]]; then echo "ParaView:       $out/cast.xdmf"; fi
  local im
  for im in top side fibres; do
    if [[ -f "$out/$im.png" ]]; then echo "image:          $out/$im.png"; fi
  done
  if [[ $record -eq 1 && -f "$out/cast.bag" ]]; then
    echo "bag:            $out/cast.bag (images from it: launch_free_scripts/render.sh $out/cast.bag)"
  fi
  if [[ ($1 -eq 130 || $1 -eq 143) && -f "$out/cast.h5" ]]; then
    echo "interrupted; continue without ROS: $SFRSCC_BUILD/devel/lib/sfrscc_dem/sfrscc_cast --restart $out/cast.h5"
  fi
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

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
  master_answers || { sfrscc_log "rosmaster did not start:"; cat "$ros_home/rosmaster.log" >&2; exit 1; }
  sfrscc_log "private master $ROS_MASTER_URI (rosmaster pid $master_pid)"
fi

ns="/sfrscc_dem_node"
# The node's topics (README "The ROS node"); the ROS recording test checks this list against
# what the node advertises.
topics=(/clock "$ns/scenario" "$ns/status" "$ns/orientation" "$ns/fibres/poses" "$ns/fibres/states"
        "$ns/markers" "$ns/concrete" "$ns/image/top" "$ns/image/side" "$ns/image/fibres")
if [[ $record -eq 1 ]]; then
  rm -f "$out/cast.bag" "$out/cast.bag.active"
  /usr/lib/rosbag/record -O "$out/cast.bag" "${topics[@]}" >"$out/record.log" 2>&1 &
  rec_pid=$!
  sfrscc_log "rosbag record pid $rec_pid -> $out/cast.bag"
  # The recorder subscribes before the node starts, so that the bag holds the cast from t = 0.
  subscribed() {
    timeout 3 /usr/bin/python3 -c 'import os, sys, xmlrpc.client
_, _, (pubs, subs, srvs) = xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).getSystemState("/sfrscc_probe")
sys.exit(0 if any(t == sys.argv[1] for t, _ in subs) else 1)' "$ns/status" 2>/dev/null
  }
  for _ in $(seq 100); do subscribed && break; kill -0 "$rec_pid" 2>/dev/null || break; sleep 0.1; done
  subscribed || { sfrscc_log "rosbag record did not subscribe:"; cat "$out/record.log" >&2; exit 1; }
fi

node_args=(__name:=sfrscc_dem_node _scenario:="$scenario_file" _output_dir:="$out" _publish_clock:=true
           _image_period:="$image_period")
if [[ -n "$threads" ]]; then node_args+=(_threads:="$threads"); fi
# Line-buffered: the node's log reaches a file as it happens, not at exit.
stdbuf -oL "$node_exe" "${node_args[@]}" &
node_pid=$!
cast_started=1
sfrscc_log "sfrscc_dem_node pid $node_pid; progress: ROS_MASTER_URI=$ROS_MASTER_URI launch_free_scripts/monitor.sh"
# On a terminal, the progress line is shown here too.
if [[ -t 2 ]]; then
  bash "$SFRSCC_SRC/launch_free_scripts/monitor.sh" >&2 &
  monitor_pid=$!
  sfrscc_log "monitor.sh pid $monitor_pid"
fi
node_rc=0
wait "$node_pid" || node_rc=$?
node_pid=""
[[ $node_rc -eq 0 ]] || sfrscc_log "sfrscc_dem_node exited with status $node_rc"
stop_pid "$monitor_pid" TERM 5; monitor_pid=""
if [[ $record -eq 1 ]]; then
  stop_pid "$rec_pid" INT 10; rec_pid=""
fi

print_outputs "$node_rc"
exit "$node_rc"
