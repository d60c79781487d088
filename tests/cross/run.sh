#!/bin/sh
# `make cross`: generated/ on the embedded targets (issue 8).
#
# For the host compiler and each Debian cross compiler (arm-linux-gnueabihf-gcc: 32-bit ARM,
# aarch64-linux-gnu-gcc) that is installed:
#  1. generated/ is copied alone and built, unchanged, with its own Makefile under
#     -std=c99 -Wall -Wextra -Werror -pedantic (plus -fstack-usage -fcallgraph-info=su);
#  2. tests/cross/report.py reports .text, the worst stack per entry point and any call to an
#     allocator or to I/O (goals: none, <= 8 KB, <= 240 KB);
#  3. tests/cross/test_vectors.c, with the vectors the test suite computed on x86-64
#     (build/cross/parloco_vectors.h, tests/cross/vectors.py), runs under qemu-user and must
#     match to 1e-12; again with multiply-add contraction (-ffp-contract=fast), which a
#     robot build outside ISO mode gets by default.
# A target whose compiler or qemu is missing is SKIPPED with a message (exit 0); a failure of
# any stage that ran exits 1. The summary is in build/cross/summary.txt.
set -eu
cd "$(dirname "$0")/../.."
PYTHON=${PYTHON:-.venv/bin/python}
OUT=build/cross
STRICT="-std=c99 -Wall -Wextra -Werror -pedantic"
mkdir -p "$OUT"
"$PYTHON" tests/cross/vectors.py "$OUT/parloco_vectors.h" >/dev/null
# A robot's own folder (issue 12): Go1's, written by parloco derive from example-robot-data's
# URDF, built and reported on every target like generated/ (skipped when the URDF is missing).
rm -rf "$OUT/robot_go1"
if go1=$("$PYTHON" -c "from parloco_gen.example_robots import urdf_path; print(urdf_path('go1'))" 2>/dev/null); then
    PYTHONHASHSEED=0 "$PYTHON" -m derive.robot_folder --urdf "$go1" --name go1 --out "$OUT/robot_go1" >/dev/null
else
    echo "cross: example-robot-data not installed: the Go1 folder is SKIPPED" | tee -a "$OUT/summary.txt"
fi
: >"$OUT/summary.txt"
failed=0

run_target() { # name compiler size nm runner extra_fma_flags
    name=$1 cc=$2 size_tool=$3 nm_tool=$4 runner=$5 fma=$6
    host=""; [ "$name" = x86_64-host ] && host="--host"  # the .text goal is the embedded targets
    dir="$OUT/$name"
    if ! command -v "$cc" >/dev/null 2>&1; then
        echo "cross: $cc not installed: $name SKIPPED (apt-get install gcc-$name)" | tee -a "$OUT/summary.txt"
        return 0
    fi
    if [ -n "$runner" ] && ! command -v "${runner%% *}" >/dev/null 2>&1; then
        echo "cross: ${runner%% *} not installed: $name SKIPPED (apt-get install qemu-user)" | tee -a "$OUT/summary.txt"
        return 0
    fi
    rm -rf "$dir" && mkdir -p "$dir/generated"
    cp generated/* "$dir/generated/"
    echo "== $name ($cc)"
    if ! make -s -C "$dir/generated" CC="$cc" AR="${cc%gcc}ar" \
            CFLAGS="$STRICT -O2 -fstack-usage -fcallgraph-info=su" >"$dir/build.log" 2>&1; then
        echo "cross: $name: generated/ does not build warning-free:"; cat "$dir/build.log"
        failed=1; return 0
    fi
    echo "  generated/ built unchanged with $STRICT -O2: no warnings"
    # shellcheck disable=SC2086
    if ! "$PYTHON" tests/cross/report.py "$dir/generated" "$size_tool" "$nm_tool" --json "$dir/report.json" $host; then
        failed=1
    fi
    for variant in plain fma; do
        flags="$STRICT -O2"
        [ "$variant" = fma ] && flags="-std=gnu99 -O2 -ffp-contract=fast $fma"
        # shellcheck disable=SC2086
        $cc $flags -I"$dir/generated" -I"$OUT" tests/cross/test_vectors.c "$dir"/generated/*.c -lm \
            -o "$dir/test_vectors_$variant"
        # shellcheck disable=SC2086
        if result=$($runner "$dir/test_vectors_$variant"); then :; else failed=1; fi
        echo "  vectors ($variant): ${result##*test_vectors: }"
        eval "result_$variant=\"\${result##*worst deviation }\""
    done
    if [ -d "$OUT/robot_go1" ]; then
        rm -rf "$dir/robot_go1" && cp -r "$OUT/robot_go1" "$dir/robot_go1"
        if ! make -s -C "$dir/robot_go1" CC="$cc" AR="${cc%gcc}ar" \
                CFLAGS="$STRICT -O2 -fstack-usage -fcallgraph-info=su" >"$dir/robot_build.log" 2>&1; then
            echo "cross: $name: the Go1 folder does not build warning-free:"; cat "$dir/robot_build.log"
            failed=1
        else
            echo "  Go1 folder (parloco derive --urdf) built with $STRICT -O2: no warnings"
            if ! "$PYTHON" tests/cross/report.py "$dir/robot_go1" "$size_tool" "$nm_tool" --json "$dir/robot_report.json"; then
                failed=1
            fi
            stack=$("$PYTHON" -c "import json,sys; r=json.load(open(sys.argv[1])); s=r['stack']; k=max(s,key=s.get); print(f'{s[k]} B ({k})')" "$dir/robot_report.json")
            echo "cross: $name: Go1 folder .text $("$PYTHON" -c "import json,sys; print(json.load(open(sys.argv[1]))['text'])" "$dir/robot_report.json") B, worst stack $stack" >>"$OUT/summary.txt"
        fi
    fi
    text=$("$PYTHON" -c "import json,sys; r=json.load(open(sys.argv[1])); print(r['text'])" "$dir/report.json")
    stack=$("$PYTHON" -c "import json,sys; r=json.load(open(sys.argv[1])); s=r['stack']; k=max(s,key=s.get); print(f'{s[k]} B ({k})')" "$dir/report.json")
    echo "cross: $name: .text $text B, worst stack $stack; vs x86-64: worst deviation ${result_plain}, with FMA contraction ${result_fma}" >>"$OUT/summary.txt"
}

run_target x86_64-host gcc size nm "" ""
run_target arm-linux-gnueabihf arm-linux-gnueabihf-gcc arm-linux-gnueabihf-size arm-linux-gnueabihf-nm \
    "qemu-arm -L /usr/arm-linux-gnueabihf" "-mfpu=neon-vfpv4"
run_target aarch64-linux-gnu aarch64-linux-gnu-gcc aarch64-linux-gnu-size aarch64-linux-gnu-nm \
    "qemu-aarch64 -L /usr/aarch64-linux-gnu" ""
echo "== summary"
cat "$OUT/summary.txt"
exit $failed
