#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The sanitizer legs of CI (after `scripts/go.sh test`, which installs what is needed).
#   bash scripts/sanitize.sh asan   AddressSanitizer + UndefinedBehaviorSanitizer: core, the
#                                   camera sources, workbench-cli, melfa-sim and all their
#                                   tests, the file-format fuzzers at WB_FUZZ_CASES (default
#                                   10^4) cases each; the NMPC experiments (long simulations,
#                                   4 min under ASan) and the vision grid (a few hundred lit
#                                   renders) are left to the normal leg
#   bash scripts/sanitize.sh tsan   ThreadSanitizer: the tests that run real threads (engine,
#                                   lock-free buffers, sample drain, camera workers and fusion,
#                                   encoder monitor)
# Both build without the GUI (WB_BUILD_GUI=OFF) in build-asan/ or build-tsan/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mode=${1:-}
jobs=$(nproc)
configure() {  # <dir> <sanitizers> [extra cmake args...]
  local dir=$1 san=$2
  shift 2
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWB_SANITIZE="$san" -DWB_BUILD_GUI=OFF \
    -DWB_BUILD_BENCH=OFF -DWB_WERROR=ON "$@" >/dev/null
}
# The kernel may place mappings where the sanitizers' shadow memory must go (high ASLR
# entropy); without address randomisation their layout always fits.
norandom=()
if command -v setarch >/dev/null && setarch "$(uname -m)" -R true 2>/dev/null; then norandom=(setarch "$(uname -m)" -R); fi

case "$mode" in
  asan)
    configure build-asan address,undefined -DWB_FUZZ_CASES="${WB_FUZZ_CASES:-10000}"
    cmake --build build-asan -j "$jobs"
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
    export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers/lsan.supp
    # OpenCV's GStreamer video backend probes devices through plugins it unloads again, whose
    # leaks LeakSanitizer cannot attribute; the camera tests open files through FFmpeg.
    export OPENCV_VIDEOIO_PRIORITY_GSTREAMER=0
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # The NMPC experiments run whole closed-loop simulations and the vision grid renders a few
    # hundred lit scenes (their code is in the unit tests, which do run here): left out to
    # keep .ci/run on a fresh root near 45 minutes.
    "${norandom[@]}" ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE package -E '^(Nmpc(Horizons|Obstacles)|VisionGrid)\.'
    ;;
  tsan)
    # test_melfa_loopback is left out: it holds real-time deadlines against melfa-sim that
    # ThreadSanitizer's slowdown on two cores cannot meet (its threads are the engine's, which
    # test_threads and test_engine cover).
    tests=(test_latest_value test_threads test_engine test_record test_encoder_live test_camera_sources)
    configure build-tsan thread
    cmake --build build-tsan -j "$jobs" --target "${tests[@]}"
    export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp
    for t in "${tests[@]}"; do
      exe=$(find build-tsan/tests -type f -name "$t" -perm -u+x | head -n 1)
      echo "sanitize.sh: ThreadSanitizer: $t"
      (cd "$(dirname "$exe")" && "${norandom[@]}" "./$t" --gtest_brief=1)
    done
    ;;
  *)
    sed -n '3,12p' "$0" | sed 's/^# \{0,1\}//'
    [ "$mode" = -h ] || [ "$mode" = --help ] && exit 0
    exit 2
    ;;
esac
