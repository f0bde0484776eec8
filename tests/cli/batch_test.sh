#!/usr/bin/env bash
# The folder form of clean, fill and filter (docs/howto/batch.md): every *.c3d of a folder
# into an output folder, on --jobs threads. Each good take's output is byte for byte the
# single-file command's, whatever the number of jobs, and its log is what that command
# prints; a corrupt take and a file that is not C3D fail with their errors while the rest are
# done; the summary and the JSON report list every file; the exit status says whether any
# failed; bad requests are refused before any work.
# Usage: batch_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
source "$(dirname "$0")/harness.sh" "$@"

"$gapless" synth "$work/synth" >/dev/null || { echo "FAILED: gapless synth"; echo "0 passed, 1 failed"; exit 1; }
# The takes: four of the synthetic session (two under the sanitizers), a truncated copy of
# one, a text file named .c3d; beside them a file that is not *.c3d and a subfolder, which
# the batch leaves alone.
good=(cat mother table-black wooden)
[ "${GAPLESS_QUICK:-0}" = 1 ] && good=(cat wooden)
mkdir -p "$work/takes/sub" "$work/good"
for n in "${good[@]}"; do cp "$work/synth/$n.c3d" "$work/takes/" && cp "$work/synth/$n.c3d" "$work/good/"; done
head -c 3000 "$work/synth/cat.c3d" >"$work/takes/broken.c3d"
echo "these are my notes, not a recording" >"$work/takes/notes.c3d"
echo "read me" >"$work/takes/README.txt"
cp "$work/synth/pretty.c3d" "$work/takes/sub/"
all=(broken "${good[@]}" notes)
bad=(broken notes)

# The single-file command on each take: the reference outputs, logs and errors.
# single NAME COMMAND-ARGS...: into $work/single-NAME/
single() {
  local name=$1; shift
  mkdir -p "$work/single-$name"
  for n in "${good[@]}"; do
    "$gapless" "$@" "$work/takes/$n.c3d" "$work/single-$name/$n.c3d" >"$work/single-$name/$n.stdout" 2>/dev/null ||
      echo "single-file $name failed on $n" >>"$work/single-errors"
  done
  for n in "${bad[@]}"; do
    "$gapless" "$@" "$work/takes/$n.c3d" "$work/single-$name/$n.c3d" >/dev/null 2>"$work/single-$name/$n.stderr" &&
      echo "single-file $name did not fail on $n" >>"$work/single-errors"
  done
}
single clean clean
single fill fill --method pchip --max-gap 60
single filter filter --despike --lowpass 6
check "the single-file commands work on the good takes and fail on the bad ones" bash -c "[ ! -s '$work/single-errors' ] || { cat '$work/single-errors'; exit 1; }"

# same_outputs NAME DIR: every good take's output in DIR is the single-file command's, byte
# for byte; its log is what that command printed but for the path of the "wrote" line.
same_outputs() {
  local name=$1 dir=$2 n
  for n in "${good[@]}"; do
    cmp "$work/single-$name/$n.c3d" "$dir/$n.c3d" || return 1
    diff <(grep -v '^wrote ' "$work/single-$name/$n.stdout") <(grep -v '^wrote ' "$dir/$n.log") || return 1
    grep -qx "wrote $dir/$n.c3d" "$dir/$n.log" || return 1
  done
}

# run_batch NAME JOBS COMMAND-ARGS...: the folder form into $work/NAME-jJOBS, stdout, stderr
# and exit status kept.
run_batch() {
  local name=$1 jobs=$2; shift 2
  "$gapless" "$@" "$work/takes" -o "$work/$name-j$jobs" --jobs "$jobs" --report "$work/$name-j$jobs.json" \
    >"$work/$name-j$jobs.stdout" 2>"$work/$name-j$jobs.stderr"
  echo $? >"$work/$name-j$jobs.rc"
}
for jobs in 1 2; do
  run_batch clean $jobs clean
  run_batch fill $jobs fill --method pchip --max-gap 60
  run_batch filter $jobs filter --despike --lowpass 6
done

# The checks of one command's batch, $work/NAME-j2 (and -j1), as functions for `check`.
same_jobs() { # NAME: --jobs 1 and --jobs 2 wrote the same outputs and logs
  local n
  for n in "${good[@]}"; do
    cmp "$work/$1-j1/$n.c3d" "$work/$1-j2/$n.c3d" || return 1
    diff <(grep -v '^wrote ' "$work/$1-j1/$n.log") <(grep -v '^wrote ' "$work/$1-j2/$n.log") || return 1
  done
}
failed_status() { # NAME: exit status 1, and how many failed
  [ "$(cat "$work/$1-j2.rc")" = 1 ] && grep -qxF "gapless: error: 2 of ${#all[@]} files failed (broken.c3d, notes.c3d); their errors are above and in their logs in $work/$1-j2" "$work/$1-j2.stderr"
}
failed_errors() { # NAME: the bad takes FAILED with the single-file command's error, on stderr and in their logs
  local n e
  for n in "${bad[@]}"; do
    e=$(sed -n 's/^gapless: error: //p' "$work/single-$1/$n.stderr")
    [ -n "$e" ] && grep -qxF "FAILED  $n.c3d: $e" "$work/$1-j2.stderr" && grep -qxF "gapless: error: $e" "$work/$1-j2/$n.log" || return 1
  done
}
progress_lines() { # NAME: one line per finished take, no progress bar (stderr is not a terminal)
  local n
  for n in "${good[@]}"; do grep -Eq "^ok  $n\.c3d  [0-9]+\.[0-9] s\$" "$work/$1-j2.stderr" || return 1; done
  [ "$(grep -c '^ok  \|^FAILED  ' "$work/$1-j2.stderr")" = ${#all[@]} ] && ! grep -q 'ETA' "$work/$1-j2.stderr"
}
found_takes() { # NAME: says how many takes it found; leaves the subfolder and other files alone; a log per take
  local b=$work/$1-j2
  head -1 "$b.stdout" | grep -qF "$1: ${#all[@]} files (*.c3d in $work/takes), 2 jobs; outputs and logs (NAME.log) in $b" &&
    [ ! -e "$b/pretty.c3d" ] && [ ! -e "$b/README.txt" ] && [ ! -e "$b/broken.c3d" ] && [ ! -e "$b/notes.c3d" ] &&
    [ -s "$b/broken.log" ] && [ -s "$b/notes.log" ] && [ "$(ls "$b" | wc -l)" = $((${#all[@]} + ${#good[@]})) ]
}
summary_table() { # NAME: every take with its status, the failures with their errors, the totals
  local b=$work/$1-j2 n
  for n in "${good[@]}"; do grep -Eq "^$n\.c3d +ok +[0-9]+\.[0-9]{2} +[0-9]+ +[0-9]+ +[0-9]+ +[0-9]+" "$b.stdout" || return 1; done
  for n in "${bad[@]}"; do grep -Eq "^$n\.c3d +failed +[0-9.]+ +- +- +- +-" "$b.stdout" && grep -q "^  $n.c3d: " "$b.stdout" || return 1; done
  grep -q "^total: ${#all[@]} files, ${#good[@]} ok, 2 failed; over the ok files gaps [0-9]* → [0-9]*, missing marker-frames" "$b.stdout" &&
    grep -q ' with 2 jobs$' "$b.stdout"
}
report_json() { # NAME: the JSON report: every take in order with its status, error and the single-file command's gap totals
  python3 - "$work/$1-j2.json" "$work/single-$1" "${all[*]}" "${bad[*]}" <<'PY'
import json, sys, re
report = json.load(open(sys.argv[1])); single = sys.argv[2]
names, bad = sys.argv[3].split(), sys.argv[4].split()
assert [f["file"] for f in report["files"]] == sorted(n + ".c3d" for n in names), report  # by name
assert report["failed"] == len(bad) and report["ok"] == len(names) - len(bad) and report["jobs"] == 2, report
for f in report["files"]:
    n = f["file"][:-4]
    assert f["log"] == n + ".log" and f["seconds"] >= 0, f
    if n in bad:
        error = open(f"{single}/{n}.stderr").read().strip().removeprefix("gapless: error: ")
        assert f["status"] == "failed" and f["error"] == error and f["gaps_after"] is None, (f, error)
        continue
    assert f["status"] == "ok" and f["error"] is None, f
    text = open(f"{single}/{n}.stdout").read()
    # The gap totals the single-file command prints: fill's before/after, clean's input/output.
    before = re.search(r"(?:^before: |^input: .*; )(\d+) gaps, (\d+) missing", text, re.M)
    after = re.search(r"(?:^after:  |^output: .*; )(\d+) gaps, (\d+) missing", text, re.M)
    if report["command"] == "filter":
        spikes = sum(int(m) for m in re.findall(r"replaced (\d+) samples", text))
        assert f["spikes"] == spikes and f["gaps_before"] == f["gaps_after"], (f, spikes)
        continue
    assert before and after, text
    assert (f["gaps_before"], f["missing_before"]) == (int(before[1]), int(before[2])), (f, before[0])
    assert (f["gaps_after"], f["missing_after"]) == (int(after[1]), int(after[2])), (f, after[0])
    assert f["gaps_after"] < f["gaps_before"], f
PY
}
for name in clean fill filter; do
  check "$name DIR -o OUTDIR --jobs 2: each good take's output and log are the single-file command's" same_outputs $name "$work/$name-j2"
  check "$name --jobs 1 and --jobs 2 write the same outputs and logs" same_jobs $name
  check "$name of a folder with failed takes exits with status 1 and says how many failed" failed_status $name
  check "$name reports the corrupt take and the text file FAILED with the single-file command's error" failed_errors $name
  check "$name prints one line per finished take on a stderr that is not a terminal" progress_lines $name
  check "$name says how many takes it found and leaves the subfolder and other files alone" found_takes $name
  check "$name's summary table lists every take with its status, and the totals" summary_table $name
  check "$name --report writes the summary as JSON" report_json $name
done

# On a terminal (script(1) gives the command one), a progress bar instead of the lines.
if command -v script >/dev/null; then
  check "on a terminal stderr shows a progress bar, the failures above it" bash -c \
    "script -qc \"'$gapless' fill --method pchip '$work/takes' -o '$work/tty' --jobs 2 >/dev/null\" /dev/null >'$work/tty.txt';
     grep -q '\] ${#all[@]}/${#all[@]} files, 2 failed, ETA 0:00' '$work/tty.txt' && grep -q '\[=*> *\] [0-9]*/${#all[@]} files, ' '$work/tty.txt' &&
     grep -q 'FAILED  broken.c3d: ' '$work/tty.txt' && ! grep -q '^ok  ' '$work/tty.txt'"
fi
# The reader's note of renamed labels goes to each take's log, once per take, from any thread.
if [ -f "$data/Sample_Jump2.c3d" ]; then
  mkdir -p "$work/labels"
  for n in a b c; do cp "$data/Sample_Jump2.c3d" "$work/labels/$n.c3d"; done
  check "the note of renamed labels is in every take's log, not on stderr" bash -c \
    "'$gapless' fill --method linear '$work/labels' -o '$work/labels-out' --jobs 3 >/dev/null 2>'$work/labels.err' &&
     for n in a b c; do grep -qx \"$work/labels/\$n.c3d: 13 repeated labels shown renamed: .*\" '$work/labels-out/'\$n.log || exit 1; done &&
     ! grep -q 'renamed' '$work/labels.err'"
fi

# A folder of good takes only: exit status 0; a second run into the same folder is refused
# unless --overwrite.
check "clean of a folder of good takes exits with status 0, --jobs 0 using the cores" bash -c \
  "'$gapless' clean '$work/good' -o '$work/good-out' --jobs 0 >'$work/good.stdout' &&
   grep -q '^total: ${#good[@]} files, ${#good[@]} ok, 0 failed; ' '$work/good.stdout'"
check "a second run into the same folder replaces its outputs only with --overwrite" bash -c \
  "'$gapless' clean '$work/good' -o '$work/good-out' --overwrite >/dev/null && cmp '$work/good-out/cat.c3d' '$work/single-clean/cat.c3d'"
fails_with "a second run into the same folder without --overwrite is refused, naming the files" \
  "already holds $((2 * ${#good[@]})) of the outputs and logs (cat.c3d, cat.log, " \
  "$gapless" clean "$work/good" -o "$work/good-out"

# Refused before any work: nothing on stdout, no output folder made.
refused() { # refused NAME TEXT COMMAND...
  local name=$1 text=$2; shift 2
  rm -rf "$work/refused"
  "$@" >"$work/out" 2>"$work/err"; local rc=$?
  if [ $rc -eq 1 ] && grep -qF -- "$text" "$work/err" && [ ! -s "$work/out" ] && [ ! -e "$work/refused" ]; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1)); echo "FAILED: $name (exit $rc)"; cat "$work/out" "$work/err"
  fi
}
refused "a folder IN with a positional OUT" \
  "cannot read \"$work/takes\" as one take: it is a folder, not a file; to clean every *.c3d in it give -o OUTDIR instead of OUT (\"$work/refused\")" \
  "$gapless" clean "$work/takes" "$work/refused"
refused "a folder IN without -o" "is a folder: give -o OUTDIR" "$gapless" fill "$work/takes"
refused "OUTDIR is the input folder" "-o \"$work/takes/.\" is the input folder: the outputs would overwrite the takes" \
  "$gapless" filter --despike "$work/takes" -o "$work/takes/."
refused "--jobs -1" "gapless: error: --jobs must be a whole number from 0 to 1024, got -1" \
  "$gapless" clean "$work/takes" -o "$work/refused" --jobs -1
refused "--jobs two" "--jobs must be a whole number from 0 to 1024, got \"two\"" \
  "$gapless" fill "$work/takes" -o "$work/refused" --jobs two
refused "the folder options with a file IN" "-o/--output, --jobs are for a folder IN" \
  "$gapless" clean "$work/takes/cat.c3d" -o "$work/refused" --jobs 2
refused "a folder IN that does not exist" "cannot read \"$work/nope\": no such file or folder" \
  "$gapless" fill "$work/nope" -o "$work/refused"
mkdir -p "$work/empty"
refused "a folder without takes" "no *.c3d files in \"$work/empty\" (its subfolders are not read)" \
  "$gapless" clean "$work/empty" -o "$work/refused"
refused "a frame range on a folder" "a frame range (@FIRST:LAST) takes one file" \
  "$gapless" clean "$work/takes@1:100" -o "$work/refused"
refused "--dry-run of a folder" "--dry-run takes one file" "$gapless" fill --dry-run "$work/takes" -o "$work/refused"
refused "a bad option is refused once, before any take is read" "nothing to do: give --despike" \
  "$gapless" filter "$work/takes" -o "$work/refused"
echo '{"fill": {"methd": "auto"}}' >"$work/typo.json"
refused "a bad clean config is refused once, before any take is read" 'unknown option "fill.methd"' \
  "$gapless" clean --config "$work/typo.json" "$work/takes" -o "$work/refused"
refused "--report that is one of the outputs" "--report \"$work/refused/cat.log\" is one of the batch's outputs" \
  "$gapless" clean "$work/good" -o "$work/refused" --report "$work/refused/cat.log"
refused "--report that is one of the takes" "refusing to overwrite the input file \"$work/good/cat.c3d\"" \
  "$gapless" clean "$work/good" -o "$work/refused" --report "$work/good/cat.c3d"
refused "--report in a folder that does not exist" "cannot write \"$work/missing/report.json\": the folder \"$work/missing\" does not exist" \
  "$gapless" clean "$work/good" -o "$work/refused" --report "$work/missing/report.json"
check "--help of clean, fill and filter shows the folder form" bash -c \
  "'$gapless' clean --help | grep -q 'takes -o clean --jobs 2' && '$gapless' fill --help | grep -q 'takes -o filled --jobs 2' &&
   '$gapless' filter --help | grep -q 'takes -o smooth --jobs 0'"

finish
