#!/usr/bin/env bash
# Build the C rasterizer with AddressSanitizer and UBSan (with float-cast-overflow, which gcc
# leaves out of "undefined") in a scratch copy of the tree and run the test suite against it,
# then the fuzzer (FUZZ_CALLS calls, default 20000; 0 skips it) and the ThreadSanitizer driver
# of the two-thread paths (tools/tsan.sh; TSAN=0 skips it).
# Usage: tools/sanitize.sh [pytest args...]    FUZZ_CALLS=100000 tools/sanitize.sh -x
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git -C "$top" ls-files -z | (cd "$top" && xargs -0 cp --parents -t "$work")
cd "$work"
# -march=native as the normal build has it, so the SIMD loops are checked too (the portable
# twins run as well: the tests select them with D3D9EMU_OPT_NO_SIMD).
native=$([ "$(uname -m)" = x86_64 ] && [ -z "${D3D9EMU_PORTABLE:-}" ] && echo "-march=native" || true)
export D3D9EMU_CFLAGS="-O1 -g -std=c11 -ffp-contract=off $native -fno-omit-frame-pointer -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow"
export D3D9EMU_LDFLAGS="-fsanitize=address,undefined,float-cast-overflow"
python setup.py -q build_ext --inplace 2>&1 | grep -v -i "warn" || true
syms=$(nm -D d3d9emu/_native*.so)
grep -q __asan_report <<<"$syms" || { echo "the build is not instrumented" >&2; exit 1; }
asan=$(gcc -print-file-name=libasan.so)
ubsan=$(gcc -print-file-name=libubsan.so)
# Python itself is not instrumented: preload the runtimes; leaks of the interpreter are not ours.
export LD_PRELOAD="$asan:$ubsan" ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
python -m pytest -q -p no:cacheprovider "$@"
if [ "${FUZZ_CALLS:-20000}" != 0 ]; then
    # the fuzzer's children inherit the preloaded runtimes; a sanitizer report is a crash finding
    PYTHONPATH="$work" python tools/fuzz.py --calls "${FUZZ_CALLS:-20000}" --batch 1000 --jobs 2 --timeout 300 --seed "${FUZZ_SEED:-7}" \
        --out "$top/fuzz_findings"
fi
unset LD_PRELOAD
if [ "${TSAN:-1}" != 0 ]; then
    "$top/tools/tsan.sh"
fi
