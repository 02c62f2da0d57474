#!/usr/bin/env bash
# Installs what is missing, builds, and runs the test suite (ctest).
# --ci and --web install emscripten and chromium first, so the build includes
# the WebAssembly runtime and ctest runs the web tests (docs/web.md).
# With --ci (what .ci/run calls) it also runs, each step timed (the summary at
# the end; the figures measured are in README.md, "Tests and benchmarks"):
#   sanitizers  one clang build with AddressSanitizer + UndefinedBehaviorSanitizer
#               (+ libFuzzer coverage): the runtime's tests, the baker's readers
#               and core (scan, volume and JSON readers on hostile bytes, the
#               fuzz corpora, parallel_for, the writer); the same build makes
#               the four fuzzers
#   threads     a ThreadSanitizer build of core: parallel_for (exceptions,
#               stopping, the shared state)
#   scalar      the runtime with the scalar blend path forced
#   fuzzing     the four libFuzzer harnesses (scripts/fuzz.sh), 30 s each
# --long (with --ci) adds what does not fit CI's budget: the ThreadSanitizer
# build of the threaded acquisition stages (phantom CT, ray casting, tissue
# layers; about 100 more files to compile) and MIMIK_FUZZ_SECONDS (default
# 600) of fuzzing per harness.
# Budget: all of .ci/run under ~45 min on a loaded 2-core machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ci=0
long=0
web=0
for a in "$@"; do
  [ "$a" = "--ci" ] && ci=1 && web=1
  [ "$a" = "--web" ] && web=1
  [ "$a" = "--long" ] && long=1
done

steps=""
step_start=$SECONDS
summary() {  # the steps' times, also when a step fails
  local rc=$?
  step ""
  printf '\nsteps (wall clock):\n%s  %-34s %4d s%s\n' "$steps" "total" "$SECONDS" \
    "$([ $rc -ne 0 ] && echo ", FAILED (exit $rc)")"
}
trap summary EXIT
step() {  # step NAME: ends the previous step's clock, starts NAME's
  local now=$SECONDS
  [ -n "${step_name:-}" ] && steps+=$(printf '  %-34s %4d s' "$step_name" $((now - step_start)))$'\n'
  step_name="$1"
  step_start=$now
  [ -n "$1" ] && echo "== $1"
  return 0
}

step "dependencies"
if [ "$web" = 1 ]; then "$here/scripts/install_deps.sh" --web; else "$here/scripts/install_deps.sh"; fi
# With --web / --ci the web tests must run: the build fails without emcc
# (MIMIK_BUILD_WASM=ON) and web.browser fails, not skips, without chromium or
# playwright-core (MIMIK_WEB_REQUIRED=1).
build_args=()
if [ "$web" = 1 ]; then build_args+=(-DMIMIK_BUILD_WASM=ON); export MIMIK_WEB_REQUIRED=1; fi
step "build (Release)"
"$here/scripts/build.sh" ${build_args[@]+"${build_args[@]}"}
step "ctest (Release)"
(cd "${MIMIK_BUILD_DIR:-$here/build}" && ctest --output-on-failure -j 2)

if [ "$ci" = 1 ]; then
  # One instrumented build serves the sanitizer tests and the fuzzers.
  san="$here/build-fuzz"
  step "sanitizers: build (clang ASan+UBSan)"
  MIMIK_FUZZ_BUILD_DIR="$san" "$here/scripts/fuzz.sh" --build-only
  san_targets=(test_runtime mimik-bench test_core replay-fuzz-scan replay-fuzz-volume replay-fuzz-json
               test_readers_hostile test_scan_unit test_acquire_volume_io test_acquire_volume_hostile
               test_acquire_tissue_hu test_write)
  cmake --build "$san" --target "${san_targets[@]}" -j 2
  step "sanitizers: ctest"
  (cd "$san" && LSAN_OPTIONS="suppressions=$here/tests/acquire/volume/fuzz/lsan.supp:print_suppressions=0" \
     ctest --output-on-failure -j 2 \
       -R '^(runtime\.|core\.|scan\.(unit|readers_hostile|fuzz_corpus)$|acquire\.(volume_hostile|tissue_hu|fuzz_corpus)$|write\.)')
  # The volume readers on valid files (NRRD, NIfTI, DICOM round trips, errors);
  # not the phantom at two spacings: a geometry test, over 4 minutes under ASan.
  (cd "$san" && LSAN_OPTIONS="suppressions=$here/tests/acquire/volume/fuzz/lsan.supp:print_suppressions=0" \
     tests/acquire/volume/test_acquire_volume_io --test-case-exclude='one phantom at two spacings*')

  step "threads: build (ThreadSanitizer)"
  tsan="$here/build-tsan"
  tflags="-fsanitize=thread -fno-omit-frame-pointer"
  cmake -S "$here" -B "$tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_FLAGS="$tflags" \
    -DCMAKE_CXX_FLAGS="$tflags" -DMIMIK_BUILD_EXAMPLES=OFF -DMIMIK_BUILD_WASM=OFF >/dev/null
  tsan_targets=(test_core)
  tsan_tests='^core\.parallel_for$'
  if [ "$long" = 1 ]; then
    tsan_targets+=(test_acquire_phantom_scan test_acquire_scan_synthetic)
    tsan_tests='^(core\.parallel_for|acquire\.(phantom_scan|scan_synthetic))$'
  fi
  cmake --build "$tsan" --target "${tsan_targets[@]}" -j 2
  step "threads: ctest"
  (cd "$tsan" && TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$here/tests/tsan.supp" \
     ctest --output-on-failure -R "$tsan_tests")

  step "scalar: build + ctest"
  MIMIK_BUILD_DIR="$here/build-scalar" "$here/scripts/build.sh" \
    -DMIMIK_FORCE_SCALAR=ON -DMIMIK_BUILD_BAKER=OFF -DMIMIK_BUILD_EXAMPLES=OFF -DMIMIK_BUILD_WASM=OFF
  (cd "$here/build-scalar" && ctest --output-on-failure -j 2)

  fuzz_seconds=30
  [ "$long" = 1 ] && fuzz_seconds="${MIMIK_FUZZ_SECONDS:-600}"
  step "fuzzing (4 harnesses, $fuzz_seconds s each)"
  MIMIK_FUZZ_BUILD_DIR="$san" "$here/scripts/fuzz.sh" "$fuzz_seconds" load scan volume json
fi
