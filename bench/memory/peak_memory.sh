#!/usr/bin/env bash
# Usage: bench/memory/peak_memory.sh GAPLESS WORK_DIR [MARKERS FRAMES]
#
# Peak memory of every gapless command on one large take (default 200 markers × 100 000 frames
# at 100 Hz, a 320 MB float C3D file), measured with GNU time's maximum resident set size.
# Builds bench/memory/make_big_take.cpp with g++ into WORK_DIR, writes the take there and prints
# a Markdown table: command, seconds, peak RSS, and peak RSS against the recording in memory
# (29 bytes a marker-frame: x, y, z as doubles, a float residual, a camera-mask byte — what
# every command holds once it has read the take). Results: docs/benchmarks.md.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 GAPLESS WORK_DIR [MARKERS FRAMES]" >&2
  exit 2
fi
gapless=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$2
markers=${3:-200}
frames=${4:-100000}
[ -x /usr/bin/time ] || { echo "needs GNU time (Debian package time)" >&2; exit 2; }
mkdir -p "$work"
cd "$work"
eigen=$(pkg-config --cflags-only-I eigen3 2>/dev/null | sed 's/^-I//;s/ *$//')
[ -n "$eigen" ] || eigen=/usr/include/eigen3
if [ ! -x make_big_take ] || [ "$src/bench/memory/make_big_take.cpp" -nt make_big_take ]; then
  g++ -std=c++20 -O2 -I"$src/include" -I"$src/examples" -isystem "$eigen" \
    "$src/bench/memory/make_big_take.cpp" "$src/examples/c3d/c3d.cpp" -o make_big_take
fi
./make_big_take big.c3d "$markers" "$frames" >/dev/null
held=$((frames * markers * 29))
mb() { awk -v b="$1" 'BEGIN { printf "%.0f MB", b / 1e6 }'; }
echo "take: $markers markers x $frames frames, file $(mb "$(stat -c %s big.c3d)"), recording in memory $(mb "$held")"
echo
echo "| command | s | peak RSS | peak / recording |"
echo "|---|---|---|---|"
run() {
  local label=$1
  shift
  local status=0
  /usr/bin/time -f "%e %M" -o time.txt "$gapless" "$@" >out.txt 2>err.txt || status=$?
  read -r seconds kb <time.txt || true
  if [ "$status" -ne 0 ]; then
    echo "| \`$label\` | $seconds | exit $status: $(grep -m1 'error' err.txt || tail -1 err.txt) | |"
    return
  fi
  awk -v l="$label" -v s="$seconds" -v k="$kb" -v h="$held" \
    'BEGIN { printf "| `%s` | %s | %.0f MB | %.2f |\n", l, s, k * 1024 / 1e6, k * 1024 / h }'
}
run "info" info big.c3d
run "info --json" info --json big.c3d
run "convert" convert big.c3d out.c3d
run "fill (spline)" fill big.c3d out.c3d
run "fill --method linear" fill --method linear big.c3d out.c3d
run "fill --method rigid" fill --method rigid big.c3d out.c3d
run "fill --method auto" fill --method auto big.c3d out.c3d
run "filter --lowpass 6" filter --lowpass 6 big.c3d out.c3d
run "filter --lowpass 6 --threads 2" filter --lowpass 6 --threads 2 big.c3d out.c3d
run "filter --hampel 5" filter --hampel 5 big.c3d out.c3d
run "filter --smooth gcv" filter --smooth gcv big.c3d out.c3d
run "clean" clean big.c3d out.c3d
run "segment" segment big.c3d
run "splice (two takes)" splice --no-trim -o out.c3d big.c3d big.c3d
run "compare (with itself)" compare big.c3d big.c3d
run "plot" plot -o out.svg big.c3d
run "view" view -o out.html big.c3d
rm -f out.c3d out.svg out.html out.txt err.txt time.txt
