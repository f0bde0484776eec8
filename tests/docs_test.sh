#!/usr/bin/env bash
# The README's library example is the file examples/quickstart/quickstart.cpp (less its two
# comment lines), and the built program prints what the example promises.
# Usage: docs_test.sh README.md quickstart.cpp QUICKSTART_BINARY
set -euo pipefail
readme=$1 source=$2 binary=$3
extracted=$(awk '/^```cpp$/{on=1; next} /^```$/{if(on){exit}} on' "$readme")
expected=$(tail -n +3 "$source")
if [ "$extracted" != "$expected" ]; then
  echo "README.md's library example differs from $source:"
  diff <(echo "$extracted") <(echo "$expected") || true
  exit 1
fi
out=$("$binary")
echo "$out"
[ "$out" = "2 gaps filled, 0 left; missing before 60, after 0" ] || { echo "unexpected output"; exit 1; }
echo "1 passed, 0 failed"
