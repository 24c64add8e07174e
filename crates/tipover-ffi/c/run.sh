#!/usr/bin/env bash
# Build the tipover-ffi static library (which regenerates include/tipover.h
# with cbindgen), compile the C program with gcc against it, and run it.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
cargo build -p tipover-ffi
out="$target/debug/tipover-ffi-demo"
gcc -std=c11 -D_DEFAULT_SOURCE -Wall -Wextra -Werror -O2 \
    -I crates/tipover-ffi/include crates/tipover-ffi/c/main.c \
    "$target/debug/libtipover_ffi.a" -lm -lpthread -ldl -o "$out"
"$out" vehicles/mazzetto2013-articulated.toml
