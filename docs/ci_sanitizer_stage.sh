#!/usr/bin/env bash
# CI: the README's test command, verbatim (installs dependencies, builds Release, runs ctest);
# then the readers, the caster and their tests again under AddressSanitizer + UBSan in a second
# tree (ccache shared), with the robustness corpus and the fuzz corpora replayed
# (docs/robustness.md). Slow tests stay labelled out of both.
set -euo pipefail
cd "$(dirname "$0")/.."
bash packaging/install-deps.sh && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build build && ctest --test-dir build --output-on-failure -LE slow

echo "ci: AddressSanitizer + UndefinedBehaviorSanitizer"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRVX_SANITIZE=address,undefined \
  -DRVX_BUILD_GUI=OFF -DRVX_BUILD_BENCHMARKS=OFF
cmake --build build-asan
# detect_leaks: ITK's and DCMTK's singletons are freed by the OS at exit; leaks are not what this
# run looks for. Every UBSan finding stops the test (-fno-sanitize-recover=undefined).
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -LE 'slow|no_sanitizer' -j"$(nproc)"
