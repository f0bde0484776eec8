# Shared by the CLI test scripts (sourced, not run): the arguments every script gets, a
# scratch folder removed on exit, the two checks with their counters, and the skip when a
# program the later checks need is not installed.
# Usage in a script: source "$(dirname "$0")/harness.sh" "$@"   …checks…   finish
set -uo pipefail
gapless=$1 demo_clip=${2:-} data=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() { # check NAME COMMAND...: the command must succeed
  local name=$1; shift
  if "$@" >"$work/out" 2>"$work/err"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAILED: $name"; cat "$work/out" "$work/err"; fi
}
fails_with() { # fails_with NAME TEXT COMMAND...: exit status 1 and TEXT on stderr
  local name=$1 text=$2; shift 2
  "$@" >"$work/out" 2>"$work/err"; local rc=$?
  if [ $rc -eq 1 ] && grep -q -- "$text" "$work/err"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAILED: $name (exit $rc)"; cat "$work/out" "$work/err"; fi
}
recording_files() { # sets `files`: every shared recording, or under the sanitizers a spread
  # of eight (GAPLESS_QUICK=1, set by tests/CMakeLists.txt): Intel/DEC/MIPS, integer/float,
  # model outputs, the sign-language take, the worst fills. The release half runs them all.
  files=("$data"/*.c3d)
  if [ "${GAPLESS_QUICK:-0}" = 1 ]; then
    files=()
    for n in PiG_Motion-FlatFoot-Full walking2 kinematics_basket_sprint sub_labels Eb015vi TESTDPI \
             M1_02_v2_gest1_sample0 FunctionalLHip; do files+=("$data/$n.c3d"); done
  fi
}
skip_without() { # skip_without PROGRAM NAME REQUIRE_VARIABLE WHAT: returns when PROGRAM runs; else the
  # summary, then exit 1 when a check failed or $REQUIRE_VARIABLE is 1, and 77 (ctest: skipped)
  # otherwise, saying that WHAT did not run
  local program=$1 name=$2 require=$3 what=$4
  [ -n "$program" ] && [ -x "$(command -v "$program")" ] && return 0
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ] || exit 1
  if [ "${!require:-0}" = 1 ]; then echo "FAILED: $name not installed"; exit 1; fi
  echo "SKIPPED: $name not installed ($what did not run)"
  exit 77
}
finish() { # the summary line; the exit status says whether every check passed
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
