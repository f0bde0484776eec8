#!/usr/bin/env bash
# Usage: bench/build/header_cost.sh [CXX]
#
# What including one gapless header costs a user: for <gapless/gapless.hpp>, each room's
# umbrella, and (with --all) every public header, the compiler's user+system seconds and
# peak memory for a file that includes only it (g++ -std=c++20 -fsyntax-only, Eigen from
# pkg-config). Run from the project root on an idle machine; docs/benchmarks.md, "Build time",
# has the figures.
set -euo pipefail
cxx=${1:-g++}
all=0
[ "${2:-}" = "--all" ] && all=1
eigen=$(pkg-config --cflags-only-I eigen3 2>/dev/null | sed 's/^-I//;s/ *$//')
[ -n "$eigen" ] || eigen=/usr/include/eigen3
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
headers=(gapless/gapless.hpp)
for room in core interp geometry fill filter splice metrics; do headers+=("gapless/$room.hpp"); done
if [ $all = 1 ]; then
  while IFS= read -r h; do headers+=("$h"); done < <(cd include && find gapless -mindepth 2 -name '*.hpp' | sort)
fi
printf '%8s %7s  %s\n' seconds MB header
for h in "${headers[@]}"; do
  printf '#include <%s>\n' "$h" >"$scratch/t.cpp"
  /usr/bin/time -f '%U %S %M' -o "$scratch/time" "$cxx" -std=c++20 -fsyntax-only -Iinclude -isystem "$eigen" "$scratch/t.cpp"
  read -r user sys kb <"$scratch/time"
  awk -v u="$user" -v s="$sys" -v k="$kb" -v h="$h" 'BEGIN { printf "%8.2f %7.0f  %s\n", u + s, k / 1024, h }'
done
