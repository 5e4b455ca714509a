#!/usr/bin/env bash
# The C rasterizer's two-thread paths under ThreadSanitizer: tools/tsan/driver.c linked with
# csrc/ (the Python interpreter is not built for TSan, so a C driver runs the same entry points
# Python calls). Exits non-zero on any TSan report or a frame that differs from one thread's.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
srcs=$(python3 -c "import ast,sys; t=open('$top/d3d9emu/_build.py').read(); \
print(' '.join(ast.literal_eval(t.split('SOURCES = ',1)[1].split(']',1)[0]+']')))")
native=$([ "$(uname -m)" = x86_64 ] && echo "-march=native" || true)
(cd "$top/csrc" && gcc -O1 -g -std=c11 -ffp-contract=off $native -fsanitize=thread -fno-omit-frame-pointer \
    -I. $srcs "$top/tools/tsan/driver.c" -o "$work/driver" -lm -lpthread)
TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1" "$work/driver"
