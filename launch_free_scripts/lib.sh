# Shared helpers of the launch-free scripts. Source it; do not run it.
# Every script: installs missing Debian packages (as root) or prints the exact command,
# builds the package out of tree (incrementally), and sets up the ROS environment.

SFRSCC_SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Not "build": rosrun skips <pkg>/build/.
SFRSCC_BUILD="${SFRSCC_BUILD_DIR:-$SFRSCC_SRC/_build}"
# ROS's Python tools must run with Debian's python3, not a pyenv/venv shim.
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export ROS_LANG_DISABLE="genlisp"
export MESA_SHADER_CACHE_DISABLE=true
# OpenMP threads between parallel regions: spin briefly, then sleep. libgomp's default spin
# (300,000 iterations) collapses the engine 4-10x when the 2 cores are shared; passive waiting
# never collapses but costs a futex wake-up per region (B1a, 2 threads, quiet machine: 6.7 s
# passive, 4.8 s active, 4.9 s with 20,000 spins).
if [ -z "${OMP_WAIT_POLICY:-}" ]; then export GOMP_SPINCOUNT="${GOMP_SPINCOUNT:-20000}"; fi

sfrscc_log() { printf '[sfrscc] %s\n' "$*" >&2; }

# ensure_deps: every package of debian-packages.txt present, else install (root) or explain.
ensure_deps() {
  local missing=() pkg
  while read -r pkg; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done < "$SFRSCC_SRC/launch_free_scripts/debian-packages.txt"
  [[ ${#missing[@]} -eq 0 ]] && return 0
  local cmd="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}"
  if [[ $(id -u) -eq 0 ]]; then
    sfrscc_log "installing ${#missing[@]} Debian packages: ${missing[*]}"
    bash -c "$cmd" >&2 || { sfrscc_log "package installation failed"; return 1; }
  else
    sfrscc_log "missing Debian packages. Run as root:"
    echo "  sudo bash -c '$cmd'" >&2
    return 1
  fi
}

# build_tree DIR [cmake args...]: configure once, then incremental build with -j2.
build_tree() {
  local dir="$1"; shift
  if [[ ! -f "$dir/CMakeCache.txt" ]]; then
    cmake -S "$SFRSCC_SRC" -B "$dir" -DCMAKE_BUILD_TYPE=Release \
      -DPYTHON_EXECUTABLE=/usr/bin/python3 "$@" >&2 || return 1
  fi
  cmake --build "$dir" -j"${SFRSCC_JOBS:-2}" >&2 || return 1
}

# prepare: the Debian packages and an up-to-date build, or with SFRSCC_NO_BUILD=1 the build tree
# as it is (the tests run the scripts on the very tree ctest runs in, which must not rebuild
# under them; SFRSCC_BUILD_DIR names it).
prepare() {
  if [[ "${SFRSCC_NO_BUILD:-0}" == 1 ]]; then
    [[ -d "$SFRSCC_BUILD/devel/lib/sfrscc_dem" || -d "$SFRSCC_BUILD/bin" ]] && return 0
    sfrscc_log "SFRSCC_NO_BUILD=1 but $SFRSCC_BUILD has neither devel/lib/sfrscc_dem nor bin (build first)"
    return 1
  fi
  ensure_deps && build_tree "$SFRSCC_BUILD"
}

# sfrscc_exe NAME: the path of program NAME in the build tree: devel/lib/sfrscc_dem with ROS,
# bin/ in a tree configured with -DSFRSCC_WITH_ROS=OFF. Fails (with a message) if neither.
sfrscc_exe() {
  local d
  for d in "$SFRSCC_BUILD/devel/lib/sfrscc_dem" "$SFRSCC_BUILD/bin"; do
    [[ -x "$d/$1" ]] && { echo "$d/$1"; return 0; }
  done
  sfrscc_log "no program $1 in $SFRSCC_BUILD (devel/lib/sfrscc_dem or bin)"
  return 1
}

# ros_env: the devel space of the build (not set -u safe, so sourced with nounset off).
ros_env() {
  local had_u=0; [[ $- == *u* ]] && had_u=1 && set +u
  # shellcheck disable=SC1091
  [[ -f "$SFRSCC_BUILD/devel/setup.bash" ]] && source "$SFRSCC_BUILD/devel/setup.bash"
  [[ $had_u -eq 1 ]] && set -u
  return 0
}

# master_answers: the master of ROS_MASTER_URI answers (bounded: 3 s).
master_answers() {
  timeout 3 /usr/bin/python3 -c 'import os, xmlrpc.client; xmlrpc.client.ServerProxy(os.environ["ROS_MASTER_URI"]).getPid("/sfrscc_probe")' >/dev/null 2>&1
}

# free_port: an unused loopback TCP port.
free_port() {
  /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()'
}
