#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang with ASan+UBSan) and runs each for a time
# budget from its seed corpus, one at a time, single job: the scenario reader, the cast-file
# reader, the restart restore and (in a build with ROS, the default) the bag reader.
# usage: launch_free_scripts/fuzz.sh [seconds per harness (default 60)] [harness ...]
#   SFRSCC_FUZZ_BUILD_DIR  the build tree (default _build_fuzz; configured with clang once)
#   SFRSCC_FUZZ_ROS=0      build without ROS, and so without the bag harness (default 1:
#                          catkin with clang; a tree configured once keeps its choice)
#   SFRSCC_FUZZ_RUNS=N     stop each harness after N inputs as well (libFuzzer -runs=N)
# Working corpora grow in $SFRSCC_FUZZ_BUILD_DIR/corpus/NAME (seeded from tests/fuzz/corpus/NAME)
# and persist: a later run resumes from everything found so far;
# a crash leaves its input in $SFRSCC_FUZZ_BUILD_DIR/crashes/NAME/ and the script exits 1: copy
# it into tests/fuzz/corpus/NAME/ (fuzz_replay_NAME then runs it in every regular test run)
# and fix the reader. Prints, per harness, the inputs run and whether it stayed crash-free.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

seconds="${1:-60}"
shift || true
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "usage: $0 [seconds] [harness ...]" >&2; exit 2; }
build="${SFRSCC_FUZZ_BUILD_DIR:-$SFRSCC_SRC/_build_fuzz}"
ros="${SFRSCC_FUZZ_ROS:-1}"
if [[ -f "$build/CMakeCache.txt" ]]; then
  grep -q '^SFRSCC_WITH_ROS:BOOL=ON' "$build/CMakeCache.txt" && ros=1 || ros=0
fi
harnesses=("$@")
if [[ ${#harnesses[@]} -eq 0 ]]; then
  harnesses=(scenario cast_file restart)
  [[ "$ros" == 1 ]] && harnesses+=(bag)
fi

ensure_deps && ensure_deps debian-test-packages.txt
command -v clang++ > /dev/null || { sfrscc_log "clang++ not found (Debian: clang, libclang-rt-14-dev)"; exit 1; }
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  CC=clang CXX=clang++ cmake -S "$SFRSCC_SRC" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DSFRSCC_FUZZ=ON -DSFRSCC_BUILD_TESTS=OFF \
    -DSFRSCC_WITH_ROS=$([[ "$ros" == 1 ]] && echo ON || echo OFF) \
    $(command -v ccache > /dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache) >&2
fi
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cmake --build "$build" -j"${SFRSCC_JOBS:-2}" --target "${targets[@]}" >&2

# Leaks are checked (at the end of each run); the OpenMP runtime's thread pool is not a leak.
# A damaged HDF5 file can declare a metadata block of up to 2^64 bytes, which HDF5 mallocs
# before reading it (H5C_protect): without a sanitizer the malloc fails and the reader refuses
# the file in one line (tests/fuzz/corpus/cast_file/hdf5_huge_metadata_allocation.h5). So a C
# malloc over 2 GB returns null here as it does there; a C++ new of that size still stops the
# run (ASan's operator new reports it), so an allocation of what a damaged header declares in
# our code remains a finding.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=2048}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$SFRSCC_SRC/tests/fuzz/lsan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
status=0
summary=()
for h in "${harnesses[@]}"; do
  corpus="$build/corpus/$h" crashes="$build/crashes/$h/"
  mkdir -p "$corpus" "$crashes"
  cp -n "$SFRSCC_SRC/tests/fuzz/corpus/$h/"* "$corpus/" 2> /dev/null || true
  log="$build/fuzz_$h.log"
  sfrscc_log "fuzz_$h: $seconds s (log $log)"
  # HDF5 1.10 itself fails on some damaged files (tests/fuzz/README.md): the cast-file
  # harness runs in fork mode, which records such an input (a timeout or a crash inside HDF5)
  # and goes on; triage what it leaves in crashes/cast_file/.
  mode=()
  [[ "$h" == cast_file ]] && mode=(-fork=1 -ignore_timeouts=1 -ignore_crashes=1)
  touch "$log.start"
  set +e
  [[ -n "${SFRSCC_FUZZ_RUNS:-}" ]] && mode+=(-runs="$SFRSCC_FUZZ_RUNS")
  "$build/fuzz/fuzz_$h" "${mode[@]}" -max_total_time="$seconds" -print_final_stats=1 -timeout=30 -rss_limit_mb=4096 \
    -max_len=65536 -artifact_prefix="$crashes" "$corpus" > "$log" 2>&1
  rc=$?
  set -e
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)"
  [[ -n "$runs" ]] || runs="$(grep -o '^#[0-9]*' "$log" | tr -d '#' | tail -1 || true)"
  found="$(find "$crashes" -newer "$log.start" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)"
  if [[ $rc -eq 0 && $found -gt 0 ]]; then
    status=1
    summary+=("fuzz_$h: ${runs:-?} inputs in $seconds s, $found failing inputs recorded in $crashes (triage them)")
  elif [[ $rc -eq 0 ]]; then
    rate="$(grep -o 'exec/s:\? *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1 || true)"
    summary+=("fuzz_$h: ${runs:-?} inputs in at most $seconds s (${rate:-?} exec/s), crash-free; corpus $corpus: $(ls "$corpus" | wc -l) inputs")
  else
    status=1
    summary+=("fuzz_$h: CRASH after ${runs:-?} inputs (exit $rc): $(ls -t "$crashes" | head -1) in $crashes, see $log")
  fi
done
for line in "${summary[@]}"; do echo "$line"; done
exit $status
