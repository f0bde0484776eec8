#!/usr/bin/env bash
# Usage: tests/fuzz/run_fuzz.sh SOURCE_DIR WORK_DIR DATA_DIR [libFuzzer options...]
#
# Builds the libFuzzer target for the C3D reader (tests/fuzz/c3d_read_fuzz.cpp) with clang++-14
# (-fsanitize=fuzzer,address,undefined) in WORK_DIR, makes the seed corpus in WORK_DIR/seeds
# (the committed seeds, and the recordings of DATA_DIR cut to 4 frames when that folder exists;
# nothing is copied into the project) and runs the fuzzer on WORK_DIR/corpus (kept between
# runs), the seeds and the committed inputs of tests/fuzz/corpus, with the options given.
# A crash, hang, slow input or oversized allocation is written to WORK_DIR/artifacts/.
#
# Exit status: the fuzzer's (0: no failure); 77 (skipped) when clang++-14 or its libFuzzer
# runtime (Debian packages clang-14, libclang-rt-14-dev) is missing.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 SOURCE_DIR WORK_DIR DATA_DIR [libFuzzer options...]" >&2
  exit 2
fi
src=$(cd "$1" && pwd)
work=$2
data=$3
shift 3
cxx=${GAPLESS_FUZZ_CXX:-clang++-14}

mkdir -p "$work"
work=$(cd "$work" && pwd)
if ! command -v "$cxx" >/dev/null 2>&1; then
  echo "skipped: $cxx is not installed (Debian packages clang-14 libclang-rt-14-dev)"
  exit 77
fi
printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' >"$work/probe.cpp"
if ! "$cxx" -fsanitize=fuzzer "$work/probe.cpp" -o "$work/probe" >/dev/null 2>&1; then
  echo "skipped: $cxx cannot link a libFuzzer target (Debian package libclang-rt-14-dev)"
  exit 77
fi

eigen=$(pkg-config --cflags-only-I eigen3 2>/dev/null | sed 's/^-I//;s/ *$//')
[ -n "$eigen" ] || eigen=/usr/include/eigen3
includes=(-I"$src/include" -I"$src/examples" -I"$src/tests/fuzz" -isystem "$eigen")
warnings=(-Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)
sources=("$src/examples/c3d/c3d.cpp" "$src/examples/c3d/c3d.hpp" "$src/tests/fuzz/c3d_read_fuzz.cpp"
         "$src/tests/fuzz/c3d_fuzz_check.hpp" "$src/tests/fuzz/c3d_builder.hpp" "$src/tests/fuzz/make_seeds.cpp")
newest=$(ls -t "${sources[@]}" | head -1)
if [ ! -x "$work/c3d_read_fuzz" ] || [ ! -x "$work/c3d_make_seeds" ] || [ "$newest" -nt "$work/c3d_read_fuzz" ]; then
  echo "building $work/c3d_read_fuzz with $cxx"
  "$cxx" -std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
    "${warnings[@]}" "${includes[@]}" "$src/examples/c3d/c3d.cpp" "$src/tests/fuzz/c3d_read_fuzz.cpp" -o "$work/c3d_read_fuzz"
  "$cxx" -std=c++20 -O1 "${warnings[@]}" "${includes[@]}" "$src/examples/c3d/c3d.cpp" "$src/tests/fuzz/make_seeds.cpp" \
    -o "$work/c3d_make_seeds"
fi

rm -rf "$work/seeds"
mkdir -p "$work/seeds" "$work/corpus" "$work/artifacts"
cp "$src"/tests/fuzz/seeds/*.c3d "$work/seeds/"
if [ -d "$data" ]; then
  "$work/c3d_make_seeds" --from-recordings "$data" "$work/seeds"
else
  echo "note: the recordings folder $data is absent; fuzzing from the committed seeds only"
fi

cd "$work"
# A failure exits 1 (libFuzzer's default, 77, is ctest's "skipped"); a slow input 70.
exec "$work/c3d_read_fuzz" -artifact_prefix="$work/artifacts/" -print_final_stats=1 -error_exitcode=1 -timeout_exitcode=70 "$@" \
  "$work/corpus" "$work/seeds" "$src/tests/fuzz/corpus"
