#!/bin/sh
# C fuzzing of every public entry point of generated/ (see fuzz_strider.c for what is checked).
#
#   tests/fuzz/run.sh SECONDS RUNS
#
# 1. The standalone driver, built with $CC (any C99 compiler) under ASan/UBSan, runs RUNS
#    pseudo-random inputs from a fixed seed: deterministic, so a failure reproduces exactly;
#    then it replays tests/fuzz/regressions/ (inputs that once failed).
# 2. The same driver without sanitizers under valgrind memcheck (RUNS / 10 inputs), if valgrind
#    is installed.
# 3. libFuzzer (clang -fsanitize=fuzzer,address,undefined), coverage-guided, for SECONDS, with
#    a per-input time limit so that a hang is a failure. Its corpus persists in build/fuzz, so
#    repeated runs go deeper. Skipped, with a message, when clang or libFuzzer is missing.
# Exit status 0 only if every stage that ran passed; a crash input is kept in build/fuzz.
set -eu
cd "$(dirname "$0")/../.."
SECONDS_BUDGET=${1:-20}
RUNS=${2:-20000}
CC=${CC:-cc}
OUT=build/fuzz
mkdir -p "$OUT/corpus"
SOURCES="tests/fuzz/fuzz_main.c $(ls tests/fuzz/*.c | grep -v fuzz_main.c | tr '\n' ' ')"
STRICT="-std=c99 -Wall -Wextra -Werror -pedantic -g -O1"
SANITIZE="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"

# shellcheck disable=SC2086
$CC $STRICT $SANITIZE -DPARLOCO_FUZZ_STANDALONE -Igenerated $SOURCES generated/*.c -lm -o "$OUT/standalone"
"$OUT/standalone" "$RUNS" 1
# inputs that once failed (a libFuzzer crash file each, named for the bug), replayed every run
if ls tests/fuzz/regressions/*.bin >/dev/null 2>&1; then
    "$OUT/standalone" tests/fuzz/regressions/*.bin
fi

if command -v valgrind >/dev/null 2>&1; then
    # shellcheck disable=SC2086
    $CC $STRICT -DPARLOCO_FUZZ_STANDALONE -Igenerated $SOURCES generated/*.c -lm -o "$OUT/plain"
    valgrind -q --error-exitcode=1 --leak-check=full "$OUT/plain" $((RUNS / 10)) 2 >/dev/null
    echo "fuzz: valgrind memcheck clean on $((RUNS / 10)) inputs"
else
    echo "fuzz: valgrind not installed, memcheck stage skipped"
fi

if ! command -v clang >/dev/null 2>&1; then
    echo "fuzz: clang not installed, libFuzzer stage SKIPPED (apt-get install clang)"
    exit 0
fi
# shellcheck disable=SC2086
if ! clang -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
        -Igenerated $SOURCES generated/*.c -lm -o "$OUT/libfuzzer" 2>"$OUT/libfuzzer-build.log"; then
    echo "fuzz: clang cannot build with -fsanitize=fuzzer (libFuzzer missing), libFuzzer stage SKIPPED:"
    tail -3 "$OUT/libfuzzer-build.log"
    exit 0
fi
status=0
(cd "$OUT" && ./libfuzzer -max_total_time="$SECONDS_BUDGET" -timeout=10 -max_len=1024 \
    -print_final_stats=1 -artifact_prefix=./ corpus >libfuzzer.log 2>&1) || status=$?
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$OUT/libfuzzer.log")
coverage=$(grep -o 'cov: [0-9]*' "$OUT/libfuzzer.log" | tail -1)
if [ "$status" -ne 0 ]; then
    echo "fuzz: libFuzzer FAILED (exit $status); last lines of $OUT/libfuzzer.log:"
    grep -E 'FUZZ CHECK FAILED|ERROR|SUMMARY|runtime error|Test unit written' "$OUT/libfuzzer.log" | head -20
    echo "fuzz: reproduce with: $OUT/standalone $OUT/crash-*   (or $OUT/libfuzzer $OUT/crash-*)"
    exit 1
fi
echo "fuzz: libFuzzer ${runs:-?} inputs in ${SECONDS_BUDGET} s, ${coverage:-cov: ?}, corpus $(ls "$OUT/corpus" | wc -l) inputs: no crash, no sanitizer report, no failed check"
