#!/usr/bin/env bash
# What the command-line tool refuses, and in which words: files checked before any work,
# numbers checked in words, marker names matched with or without the "Subject:" prefix (the
# nearest names offered), guessed defaults said, and never a crash or raw library text.
# Usage: errors_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
source "$(dirname "$0")/harness.sh" "$@"

"$demo_clip" "$work/raw.c3d" >/dev/null || { echo "demo clip failed"; echo "0 passed, 1 failed"; exit 1; }
"$demo_clip" "$work/second.c3d" --seed 2 >/dev/null

# The demo-clip maker takes --help as a request, not as a file name to write.
check "gapless-demo-clip --help prints its usage and writes nothing" bash -c \
  "cd '$work' && '$demo_clip' --help | grep -q 'usage: gapless-demo-clip' && [ ! -e ./--help ]"
fails_with "gapless-demo-clip -o is refused as an option, not written" "usage: gapless-demo-clip" \
  bash -c "cd '$work' && '$demo_clip' -o; rc=\$?; [ ! -e ./-o ] && exit \$rc"
mkdir "$work/folder"

# refused_first NAME TEXT COMMAND...: exit 1, TEXT on stderr, nothing on stdout (no work
# was done before the refusal) and no raw library text.
refused_first() {
  local name=$1 text=$2; shift 2
  "$@" >"$work/out" 2>"$work/err"; local rc=$?
  if [ $rc -eq 1 ] && grep -q -- "$text" "$work/err" && [ ! -s "$work/out" ] &&
     ! grep -Eq 'json\.exception|filesystem error|Value .* not in range|sosfilt_zi' "$work/err"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1)); echo "FAILED: $name (exit $rc)"; cat "$work/out" "$work/err"
  fi
}

# 1. No crash on an empty list of methods.
refused_first "demo --methods \"\" is refused" '--methods names no method' "$gapless" demo --methods "" "$work/demo1"
refused_first "demo --methods , is refused" '--methods names no method' "$gapless" demo --methods "," "$work/demo2"
refused_first "demo --methods names a method twice" 'names linear twice' "$gapless" demo --methods linear,linear "$work/demo3"

# 2. Files: checked before any work, in words.
refused_first "fill into a missing folder" "the folder \"$work/missing\" does not exist" \
  "$gapless" fill "$work/raw.c3d" "$work/missing/out.c3d"
refused_first "fill into a folder" 'it is a folder; give a file name' "$gapless" fill "$work/raw.c3d" "$work/folder"
refused_first "fill from a folder" 'it is a folder, not a file' "$gapless" fill "$work/folder" "$work/out.c3d"
refused_first "filter into a missing folder" 'does not exist' "$gapless" filter --lowpass 6 "$work/raw.c3d" "$work/missing/out.c3d"
refused_first "clean into a missing folder" 'does not exist' "$gapless" clean "$work/raw.c3d" "$work/missing/out.c3d"
refused_first "clean with a folder as config" 'it is a folder, not a file' \
  "$gapless" clean --config "$work/folder" "$work/raw.c3d" "$work/out.c3d"
refused_first "convert into a folder" 'it is a folder' "$gapless" convert "$work/raw.c3d" "$work/folder"
refused_first "splice --annotations into a missing folder" 'does not exist' \
  "$gapless" splice "$work/raw.c3d" "$work/second.c3d" -o "$work/ab.c3d" --annotations "$work/missing/ab.json"
refused_first "splice -o and --annotations the same file" 'given as two outputs' \
  "$gapless" splice "$work/raw.c3d" "$work/second.c3d" -o "$work/ab.c3d" --annotations "$work/ab.c3d"
refused_first "plot into a missing folder" 'does not exist' "$gapless" plot "$work/raw.c3d" -o "$work/missing/x.svg"
refused_first "plot --annotations is a folder" 'it is a folder, not a file' \
  "$gapless" plot "$work/raw.c3d" --annotations "$work/folder" -o "$work/x.svg"
refused_first "view into a folder" 'it is a folder' "$gapless" view "$work/raw.c3d" -o "$work/folder"
refused_first "segment of a folder" 'it is a folder, not a file' "$gapless" segment "$work/folder"
refused_first "compare of a missing file" 'no such file' "$gapless" compare "$work/raw.c3d" "$work/absent.c3d"
refused_first "synth into a file" 'it is a file, not a folder' "$gapless" synth "$work/raw.c3d"
refused_first "demo below a file" 'is not a folder' "$gapless" demo "$work/raw.c3d/demo"
check "the refused commands wrote nothing" bash -c "[ ! -e '$work/out.c3d' ] && [ ! -e '$work/ab.c3d' ] && [ ! -e '$work/x.svg' ]"

# 3. Numbers in words.
refused_first "--lowpass 0" '--lowpass must be above 0 Hz and below Nyquist (50 Hz for this file)' \
  "$gapless" filter --lowpass 0 "$work/raw.c3d" "$work/out.c3d"
refused_first "--lowpass above Nyquist" '--lowpass must be above 0 Hz and below Nyquist (50 Hz for this file), got 60' \
  "$gapless" filter --lowpass 60 "$work/raw.c3d" "$work/out.c3d"
refused_first "--lowpass 1e-300 is too low" 'too low.*lowest usable cutoff' \
  "$gapless" filter --lowpass 1e-300 "$work/raw.c3d" "$work/out.c3d"
refused_first "--lowpass nan" '--lowpass must be a finite number' "$gapless" filter --lowpass nan "$work/raw.c3d" "$work/out.c3d"
refused_first "--max-gap -5" '--max-gap must be a whole number of frames ≥ 0, got -5' \
  "$gapless" fill --max-gap -5 "$work/raw.c3d" "$work/out.c3d"
refused_first "--max-gap abc" '--max-gap must be a whole number of frames ≥ 0, got "abc"' \
  "$gapless" fill --max-gap abc "$work/raw.c3d" "$work/out.c3d"
refused_first "--frames -5" '--frames must be a whole number of frames ≥ 0, got -5' \
  "$gapless" splice --frames -5 "$work/raw.c3d" "$work/second.c3d" -o "$work/ab.c3d"
refused_first "--dtw-band -3" '--dtw-band must be a whole number of frames ≥ 0, got -3' \
  "$gapless" compare --dtw-band -3 "$work/raw.c3d" "$work/raw.c3d"
refused_first "--order 11" '--order must be a whole number from 1 to 10, got 11' \
  "$gapless" filter --lowpass 6 --order 11 "$work/raw.c3d" "$work/out.c3d"
refused_first "synth --seed -1" '--seed must be a whole number ≥ 0, got -1' "$gapless" synth --seed -1 "$work/synth"
refused_first "demo --seed -1" '--seed must be a whole number ≥ 0, got -1' "$gapless" demo --seed -1 "$work/demo4"
refused_first "splice --arch nan" '--arch must be a finite number from -1 to 1, got "nan"' \
  "$gapless" splice --method arched --arch nan "$work/raw.c3d" "$work/second.c3d" -o "$work/ab.c3d"
refused_first "segment --space-fraction nan" '--space-fraction must be a finite number from 0 to 1' \
  "$gapless" segment --space-fraction nan "$work/raw.c3d"
refused_first "view --trail nan" '--trail must be a finite number from 0 to 60 seconds' \
  "$gapless" view --trail nan "$work/raw.c3d" -o "$work/x.html"
refused_first "filter --smooth inf" '--smooth takes gcv, mse or an error variance' \
  "$gapless" filter --despike --smooth inf "$work/raw.c3d" "$work/out.c3d"
refused_first "segment --range reversed" '--range 300:200 is reversed' "$gapless" segment --range 300:200 "$work/raw.c3d"
refused_first "segment --range 1:2:3" 'is not FIRST:LAST' "$gapless" segment --range 1:2:3 "$work/raw.c3d"
refused_first "plot --range reversed" 'is reversed' "$gapless" plot --range 300:200 "$work/raw.c3d" -o "$work/x.svg"

# The clean configuration: checked whole before any stage runs.
echo '[]' >"$work/array.json"
refused_first "clean config []" 'config: "(the whole file)" must be an object' \
  "$gapless" clean --config "$work/array.json" "$work/raw.c3d" "$work/out.c3d"
echo '{"lowpass": {"cutoff_hz": 0}}' >"$work/zero.json"
refused_first "clean cutoff 0 before relabel and fill" 'config: "lowpass.cutoff_hz" must be above 0 Hz' \
  "$gapless" clean --config "$work/zero.json" "$work/raw.c3d" "$work/out.c3d"
echo '{"lowpass": {"cutoff_hz": 70}}' >"$work/high.json"
refused_first "clean cutoff above the file's Nyquist before relabel" '"lowpass.cutoff_hz" must be above 0 Hz and below Nyquist (50 Hz' \
  "$gapless" clean --config "$work/high.json" "$work/raw.c3d" "$work/out.c3d"
echo '{"fill": {"max_gap_frames": "long"}}' >"$work/type.json"
refused_first "clean value of the wrong type" '"fill.max_gap_frames" must be a whole number, got "long"' \
  "$gapless" clean --config "$work/type.json" "$work/raw.c3d" "$work/out.c3d"
echo '{"despike": {"method": "magic"}}' >"$work/despike.json"
refused_first "clean unknown despike method" '"despike.method" must be one of hampel, local-cubic' \
  "$gapless" clean --config "$work/despike.json" "$work/raw.c3d" "$work/out.c3d"
echo '{"fill": {"method": "affine", "donors": ["RFIN"]}}' >"$work/donors.json"
refused_first "clean affine with one donor" 'needs at least 2 donors' \
  "$gapless" clean --config "$work/donors.json" "$work/raw.c3d" "$work/out.c3d"
echo '{"virtual_markers": [{"name": "V", "donors": ["CLAV"], "ofset": [0, 0, 0]}]}' >"$work/virtual.json"
refused_first "clean unknown virtual marker key" 'unknown option "virtual_markers\[0\].ofset"' \
  "$gapless" clean --config "$work/virtual.json" "$work/raw.c3d" "$work/out.c3d"

# Donors and repeated names.
refused_first "fill affine with one donor" '--method affine needs at least 2 donors' \
  "$gapless" fill --method affine --donors RFIN "$work/raw.c3d" "$work/out.c3d"
refused_first "fill rigid with two donors" '--method rigid needs at least 3 donors' \
  "$gapless" fill --method rigid --donors RFIN,RWRA "$work/raw.c3d" "$work/out.c3d"
refused_first "fill --markers names a marker twice" '--markers: names RFIN twice' \
  "$gapless" fill --markers RFIN,RFIN "$work/raw.c3d" "$work/out.c3d"
refused_first "fill --markers: the same marker by two spellings" 'RFIN and rfin are the same marker' \
  "$gapless" fill --markers RFIN,rfin "$work/raw.c3d" "$work/out.c3d"
refused_first "a wrong name gets the nearest names" '--markers: no marker RFNI in .*; nearest: RFIN' \
  "$gapless" fill --markers RFNI "$work/raw.c3d" "$work/out.c3d"
refused_first "compare: a wrong speed marker" '--speed-markers: no marker RHNAD in .*nearest: RHAND' \
  "$gapless" compare --speed-markers RHNAD "$work/raw.c3d" "$work/raw.c3d"
check "names match whatever their case" bash -c \
  "'$gapless' fill --markers rfin --list '$work/raw.c3d' '$work/case.c3d' | grep -q '^  filled RFIN '"

# Bounded work: two takes too long for compare's time warping are refused once read, before
# any work (17 demo clips spliced: 10 216 frames, 1.04e8 frame pairs).
long=()
for k in $(seq 17); do long+=("$work/raw.c3d"); done
"$gapless" splice --no-trim -o "$work/long.c3d" "${long[@]}" >/dev/null
refused_first "compare of two 10 216-frame takes" '10216 x 10207 frames would need 0.104 GB; .*it is for sentences' \
  "$gapless" compare "$work/long.c3d" "$work/long.c3d"

# Two subjects' markers of one name: the demo clip with RWRA and RWRB relabelled A:XX and B:XX.
python3 - "$work/raw.c3d" "$work/subjects.c3d" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
assert data.count(b"RWRA") == 1 and data.count(b"RWRB") == 1
open(sys.argv[2], "wb").write(data.replace(b"RWRA", b"A:XX").replace(b"RWRB", b"B:XX"))
PY
refused_first "a name two subjects have is ambiguous" '--markers: XX is ambiguous in .*: it could be A:XX, B:XX; give the full name' \
  "$gapless" fill --markers XX "$work/subjects.c3d" "$work/out.c3d"
check "the full name of one subject's marker" bash -c \
  "'$gapless' fill --markers B:XX --list '$work/subjects.c3d' '$work/subjects-filled.c3d' | grep -q ' B:XX '"

if [ -d "$data" ]; then
  vicon=$data/Vicon.c3d
  check "fill --markers without the subject prefix" bash -c \
    "'$gapless' fill --method linear --markers WRIST,T10 '$vicon' '$work/vicon.c3d' >/dev/null"
  refused_first "a wrong name gets the nearest names, with their prefix" 'no marker WRIS in .*nearest: Daphnee:WRIST' \
    "$gapless" fill --markers WRIS "$vicon" "$work/out.c3d"
  check "plot --markers without the subject prefix" bash -c \
    "'$gapless' plot --markers WRIST '$vicon' -o '$work/vicon.svg' >/dev/null && grep -q 'Daphnee:WRIST' '$work/vicon.svg'"
  check "compare --speed-markers without the subject prefix" bash -c \
    "'$gapless' compare --json --speed-markers WRIST '$vicon' '$vicon' | grep -q 'Daphnee:WRIST'"
  check "repeated labels are said once, renamed" bash -c \
    "'$gapless' info '$data/Walking_Hybrid_2.c3d' 2>&1 >/dev/null | grep -Eq 'repeated labels shown renamed: [^ ]+_2 \\('"
  check "plot of FunctionalLHip draws markers with data and says which" bash -c \
    "'$gapless' plot '$data/FunctionalLHip.c3d' -o '$work/hip.svg' 2>'$work/hip.err' >/dev/null &&
     grep -q '(chosen: the markers with most valid frames; LWRA, LWRB, RWRA, RWRB have no data; set --markers)' '$work/hip.err'"
  fails_with "compare of FunctionalLHip with itself names the option to set" 'with --speed-markers' \
    "$gapless" compare "$data/FunctionalLHip.c3d" "$data/FunctionalLHip.c3d"
else
  echo "SKIPPED: real-recording name checks ($data is absent)"
fi

finish
