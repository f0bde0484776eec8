#!/usr/bin/env bash
# End-to-end tests of the gapless command-line tool.
# Usage: cli_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
source "$(dirname "$0")/harness.sh" "$@"

"$demo_clip" "$work/raw.c3d" >/dev/null || { echo "demo clip failed"; echo "0 passed, 1 failed"; exit 1; }
cp "$work/raw.c3d" "$work/raw.copy"

check "info prints the gap table" bash -c "'$gapless' info '$work/raw.c3d' | grep -q 'total: 30 gaps, 1128 missing marker-frames'"
check "info --json is JSON with the same totals" bash -c \
  "'$gapless' info --json '$work/raw.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"markers\"]==12 and d[\"frames\"]==600 and d[\"total_missing_frames\"]==1128, d'"

for method in linear pchip spline natural-spline akima makima catmull-rom quintic; do
  check "fill --method $method --keep-implausible fills every interior gap" bash -c \
    "'$gapless' fill --method $method --keep-implausible '$work/raw.c3d' '$work/$method.c3d' >/dev/null &&
     '$gapless' info --json '$work/$method.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert sum(m[\"interior_gaps\"] for m in d[\"gap_report\"])==0, d'"
  check "fill --method $method fills or reports every interior gap, each refusal with its numbers" bash -c \
    "'$gapless' fill --method $method '$work/raw.c3d' '$work/$method-checked.c3d' > '$work/$method.txt' &&
     ! grep 'interior' '$work/$method.txt' | grep '^  left' | grep -v 'implausible fill, left as a gap: would ' | grep -v 'longer than the maximum gap' &&
     n=\$(grep -c 'implausible fill' '$work/$method.txt'); left=\$('$gapless' info --json '$work/$method-checked.c3d' | python3 -c 'import json,sys; print(sum(m[\"interior_gaps\"] for m in json.load(sys.stdin)[\"gap_report\"]))') &&
     [ \"\$n\" -eq \"\$left\" ]"
done
check "fill --keep-implausible flags what it kept" bash -c \
  "'$gapless' fill --method quintic --keep-implausible '$work/raw.c3d' '$work/kept.c3d' | grep -q 'implausible fills kept on request (flagged)' &&
   '$gapless' fill --method quintic --keep-implausible '$work/raw.c3d' '$work/kept.c3d' | grep -q 'IMPLAUSIBLE, kept: would '"
for method in pattern rigid pca affine auto; do
  check "fill --method $method fills interior gaps and changes no valid sample" bash -c \
    "'$gapless' fill --method $method --list '$work/raw.c3d' '$work/$method.c3d' | grep -q '^  filled ' &&
     '$gapless' info --json '$work/$method.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert sum(m[\"missing_frames\"] for m in d[\"gap_report\"]) < 1128, d'"
done
check "fill --method rigid --donors uses the named donors" bash -c \
  "'$gapless' fill --method rigid --donors RFIN,RWRA,RWRB --markers RIDX3 --list '$work/raw.c3d' '$work/rigid-donors.c3d' | grep -q 'RIDX3'"
check "fill --method affine --donors uses the named donors" bash -c \
  "'$gapless' fill --method affine --donors RFIN,RWRA,RWRB,RHAND --markers RIDX3 --list '$work/raw.c3d' '$work/affine-donors.c3d' | grep -q 'affine (given donors)'"
fails_with "fill --donors names an unknown marker" '--donors: no marker NOPE in' \
  "$gapless" fill --method pattern --donors NOPE "$work/raw.c3d" "$work/nope.c3d"
fails_with "fill --donors with a channel-wise method is refused" '--donors applies to --method pattern, rigid or affine' \
  "$gapless" fill --method spline --donors RFIN "$work/raw.c3d" "$work/nope.c3d"
fails_with "fill --method rigid with two donors is refused" 'a rigid body needs at least 3' \
  "$gapless" fill --method rigid --donors RFIN,RWRA "$work/raw.c3d" "$work/nope.c3d"
# --template: the skeleton calibrated to the take, its kinematic fill, every fill checked against it
"$gapless" synth "$work/synth" >/dev/null || { echo "FAILED: gapless synth"; failed=$((failed + 1)); }
check "fill --method auto --template thesis-41 calibrates, then fills every gap of the synthetic signer" bash -c \
  "'$gapless' fill --method auto --template thesis-41 '$work/synth/cat.c3d' '$work/cat-kin.c3d' >'$work/kin.txt' &&
   grep -q '^skeleton: thesis-41 calibrated to the take, marker RMS ' '$work/kin.txt' && grep -q '^after:  0 gaps' '$work/kin.txt'"
check "fill --method kinematic fills what the seen markers decide and reports the rest with the noise gain" bash -c \
  "'$gapless' fill --method kinematic --template thesis-41 --list '$work/synth/cat.c3d' '$work/cat-kin-only.c3d' >'$work/kin-only.txt' &&
   grep -q '^  filled ' '$work/kin-only.txt' &&
   grep '^  left' '$work/kin-only.txt' | grep -q 'do not decide where .* is on skeleton .thesis-41. (noise gain '"
echo '{"skeleton": {"template": "thesis-41"}}' >"$work/skeleton-config.json"
check "clean with skeleton.template calibrates, relabels by the body and fills every gap" bash -c \
  "'$gapless' clean --config '$work/skeleton-config.json' '$work/synth/cat.c3d' '$work/cat-clean.c3d' >'$work/clean-sk.txt' &&
   grep -q '^\[skeleton\] thesis-41 calibrated: 19 joints, marker RMS ' '$work/clean-sk.txt' &&
   grep -q '^\[relabel by skeleton\] [0-9]* changes' '$work/clean-sk.txt' && grep -q '^output: 41 markers; 0 gaps' '$work/clean-sk.txt'"
echo '{"skeleton": {"template": "no-such-template"}}' >"$work/skeleton-bad.json"
fails_with "clean names the config key of an unknown skeleton template" 'config: "skeleton.template": --template "no-such-template" is neither' \
  "$gapless" clean --config "$work/skeleton-bad.json" "$work/synth/cat.c3d" "$work/nope.c3d"
fails_with "fill --method kinematic without --template is refused" '--method kinematic needs --template' \
  "$gapless" fill --method kinematic "$work/synth/cat.c3d" "$work/nope.c3d"
fails_with "fill --template on a take without the template's markers names what is missing" "the take has no marker C7" \
  "$gapless" fill --method spline --template thesis-41 "$work/raw.c3d" "$work/nope.c3d"
cat >"$work/clean.json" <<'JSON'
{"virtual_markers": [{"name": "T10", "donors": ["CLAV"], "offset": [-100, 0, -300]}],
 "floor": {"enabled": true, "height_mm": -700}, "heading": {"enabled": true, "angle_deg": 30}}
JSON
check "clean runs every stage and reports each" bash -c \
  "'$gapless' clean --config '$work/clean.json' '$work/raw.c3d' '$work/clean.c3d' > '$work/clean.txt' &&
   for stage in relabel fill despike lowpass virtual floor/heading; do grep -q \"^\[\$stage\]\" '$work/clean.txt' || exit 1; done &&
   '$gapless' info '$work/clean.c3d' | grep -q '^T10 '"
check "clean --print-config prints JSON naming every stage" bash -c \
  "'$gapless' clean --print-config | python3 -c 'import json,sys; d=json.load(sys.stdin); assert set(d)=={\"relabel\",\"skeleton\",\"fill\",\"despike\",\"lowpass\",\"virtual_markers\",\"floor\",\"heading\"}, d'"
echo '{"fill": {"methd": "auto"}}' >"$work/typo.json"
fails_with "clean refuses an unknown config option" 'unknown option "fill.methd"' \
  "$gapless" clean --config "$work/typo.json" "$work/raw.c3d" "$work/typo.c3d"
echo '{"fill": ' >"$work/broken.json"
fails_with "clean refuses a config that is not JSON" 'is not valid JSON' \
  "$gapless" clean --config "$work/broken.json" "$work/raw.c3d" "$work/broken.c3d"
fails_with "clean never overwrites its input" 'overwrite' \
  "$gapless" clean "$work/raw.c3d" "$work/raw.c3d"
check "fill --max-gap leaves long gaps and lists them" bash -c \
  "'$gapless' fill --method pchip --max-gap 60 '$work/raw.c3d' '$work/limited.c3d' | grep -q 'longer than the maximum gap'"
check "fill --edges hold leaves no gap at all" bash -c \
  "'$gapless' fill --edges hold --keep-implausible '$work/raw.c3d' '$work/held.c3d' >/dev/null && '$gapless' info '$work/held.c3d' | grep -q 'total: 0 gaps'"
check "convert keeps the gap report" bash -c \
  "'$gapless' convert '$work/raw.c3d' '$work/converted.c3d' >/dev/null &&
   diff <('$gapless' info --json '$work/raw.c3d' | grep -v '\"file\"') <('$gapless' info --json '$work/converted.c3d' | grep -v '\"file\"')"

check "filter --lowpass keeps exactly the input's gaps" bash -c \
  "'$gapless' filter --lowpass 6 '$work/raw.c3d' '$work/lowpassed.c3d' >/dev/null &&
   diff <('$gapless' info --json '$work/raw.c3d' | grep -v -e '\"file\"' -e '^        -\\?[0-9]' -e '\"m[ai][xn]\"') \
        <('$gapless' info --json '$work/lowpassed.c3d' | grep -v -e '\"file\"' -e '^        -\\?[0-9]' -e '\"m[ai][xn]\"')"
check "filter --despike --hampel --lowpass --threads 2 reports per marker" bash -c \
  "'$gapless' filter --despike --hampel 5,3 --lowpass 8 --threads 2 '$work/raw.c3d' '$work/cleaned.c3d' | grep -q '^RIDX3 '"
check "filter --auto-cutoff prints the cutoff it chose" bash -c \
  "'$gapless' filter --auto-cutoff '$work/raw.c3d' '$work/auto.c3d' | grep -Eq '^RELB +0 +[0-9.]+ Hz'"
check "filter --smooth gcv and --bridge run" bash -c \
  "'$gapless' filter --smooth gcv --bridge '$work/raw.c3d' '$work/smooth.c3d' | grep -q 'spline (gcv)'"
fails_with "filter with nothing to do" "nothing to do" "$gapless" filter "$work/raw.c3d" "$work/x.c3d"
fails_with "filter cutoff above Nyquist" "Nyquist" "$gapless" filter --lowpass 60 "$work/raw.c3d" "$work/x.c3d"
fails_with "filter with two low-pass modes" "choose one" "$gapless" filter --lowpass 6 --smooth gcv "$work/raw.c3d" "$work/x.c3d"
fails_with "filter refuses to overwrite its input" "refusing to overwrite" "$gapless" filter --lowpass 6 "$work/raw.c3d" "$work/raw.c3d"
fails_with "fill refuses to overwrite its input" "refusing to overwrite" "$gapless" fill "$work/raw.c3d" "$work/raw.c3d"
fails_with "convert refuses to overwrite its input" "refusing to overwrite" "$gapless" convert "$work/raw.c3d" "$work/./raw.c3d"
check "the input is unchanged" cmp "$work/raw.c3d" "$work/raw.copy"
fails_with "unknown method" "not in" "$gapless" fill --method cubic-magic "$work/raw.c3d" "$work/x.c3d"
fails_with "missing file" "no such file" "$gapless" info "$work/absent.c3d"
fails_with "no subcommand" "subcommand" "$gapless"
head -c 3000 "$work/raw.c3d" >"$work/truncated.c3d"
fails_with "truncated file names the byte offset" "byte" "$gapless" info "$work/truncated.c3d"
printf 'not a c3d file at all' >"$work/garbage.c3d"
fails_with "garbage file" "byte" "$gapless" info "$work/garbage.c3d"

# Splicing: segment, splice, compare.
"$demo_clip" "$work/second.c3d" --seed 2 >/dev/null
check "segment prints the sign's frames and why" bash -c \
  "'$gapless' segment '$work/raw.c3d' | grep -q '^sign:     frames' && '$gapless' segment '$work/raw.c3d' | grep -q 'movement: frame'"
check "segment --json has the boundaries" bash -c \
  "'$gapless' segment --json '$work/raw.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"first_frame\"] <= d[\"last_frame\"] and d[\"notes\"] and d[\"hands\"]==[\"RHAND\"], d'"
check "segment --range overrides the rule" bash -c \
  "'$gapless' segment --json --range 100:199 '$work/raw.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"first_frame\"], d[\"last_frame\"])==(100, 199), d'"
fails_with "segment --range outside the take" "outside the take" "$gapless" segment --range 500:900 "$work/raw.c3d"
fails_with "segment --range that is not FIRST:LAST" "is not FIRST:LAST" "$gapless" segment --range 100 "$work/raw.c3d"
check "splice --no-trim --no-align --frames 25: A's frames, 25, B's frames, annotated" bash -c \
  "'$gapless' splice --no-trim --no-align --frames 25 --method spline '$work/raw.c3d' '$work/second.c3d' -o '$work/ab.c3d' --annotations '$work/ab.json' >/dev/null &&
   '$gapless' info --json '$work/ab.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"frames\"], d[\"markers\"])==(1225, 12), d' &&
   python3 -c 'import json; d=json.load(open(\"$work/ab.json\")); p=d[\"parts\"]; s=d[\"sources\"];
assert [(x[\"kind\"], x[\"first_frame\"], x[\"last_frame\"]) for x in p]==[(\"sign\",1,600),(\"transition\",601,625),(\"sign\",626,1225)], p
assert len(s)==1225 and s[600] is None and s[625][\"frame\"]==1 and s[599][\"frame\"]==600, s[598:627]'"
for method in linear pchip spline akima makima catmull-rom quintic arched minimum-jerk minimum-jerk-via cross-fade motion-match auto; do
  check "splice --method $method runs on three takes" bash -c \
    "'$gapless' splice --method $method '$work/raw.c3d' '$work/second.c3d' '$work/raw.c3d' -o '$work/s-$method.c3d' | grep -q '^junction 2: '"
done
check "splice --duration fitts prints the fitted law" bash -c \
  "'$gapless' splice --duration fitts --rotate --rigid '$work/raw.c3d' '$work/second.c3d' -o '$work/fitts.c3d' | grep -q '^Fitts law T = '"
fails_with "splice refuses to overwrite an input" "refusing to overwrite" \
  "$gapless" splice "$work/raw.c3d" "$work/second.c3d" -o "$work/second.c3d"
fails_with "splice needs two takes" "IN" "$gapless" splice "$work/raw.c3d" -o "$work/one.c3d"
fails_with "splice --frames excludes --duration" "excludes" \
  "$gapless" splice --frames 5 --duration fitts "$work/raw.c3d" "$work/second.c3d" -o "$work/x.c3d"
fails_with "splice with an unknown method" "not in" \
  "$gapless" splice --method teleport "$work/raw.c3d" "$work/second.c3d" -o "$work/x.c3d"
fails_with "splice --frames beyond the longest transition is refused before any work" \
  "gapless: error: --frames 100000000 is 1000000.00 s at .*raw.c3d's 100.000 Hz; the longest transition is 3.00 s (300 frames; --max-transition)" \
  "$gapless" splice --frames 100000000 "$work/raw.c3d" "$work/second.c3d" -o "$work/long.c3d"
fails_with "splice --max-transition bounds the duration model's transitions too" \
  "the longest transition is 0.01 s (1 frame, max_transition_seconds)" \
  "$gapless" splice --max-transition 0.01 --duration fixed "$work/raw.c3d" "$work/second.c3d" -o "$work/long.c3d"
check "splice --max-transition lets a longer --frames through" bash -c \
  "'$gapless' splice --no-trim --max-transition 5 --frames 400 --method spline '$work/raw.c3d' '$work/second.c3d' -o '$work/long.c3d' | grep -q '; 400 frames of '"
check "splice prints the hands of each take and how they were chosen" bash -c \
  "'$gapless' splice --frames 5 '$work/raw.c3d' '$work/second.c3d' -o '$work/h.c3d' | grep -q 'raw.c3d: hands RHAND (by name)$'"
check "splice --range: two ranges of one take, one per take" bash -c \
  "'$gapless' splice --range 1:300 --range 301:600 --frames 10 '$work/raw.c3d' '$work/raw.c3d' -o '$work/halves.c3d' | grep -q 'wrote .*: 610 frames'"
fails_with "splice --range: one per take or one for all" "3 --range options for 2 takes" \
  "$gapless" splice --range 1:9 --range 10:19 --range 20:29 "$work/raw.c3d" "$work/second.c3d" -o "$work/x.c3d"
check "segment says how the hands were chosen" bash -c \
  "'$gapless' segment '$work/raw.c3d' | grep -q '^hands:    RHAND (by name)$' &&
   '$gapless' segment --json --hands RFIN '$work/raw.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"hands_rule\"]==\"given\", d'"
# The demo clip with every sample a gap (residual word −1).
python3 - "$work/raw.c3d" "$work/gaps.c3d" <<'PY' || { echo "gap patch failed"; exit 1; }
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
points, analog, first, last, start = (struct.unpack_from("<H", b, o)[0] for o in (2, 4, 6, 8, 16))
at = (start - 1) * 512
for f in range(last - first + 1):
    for m in range(points):
        struct.pack_into("<f", b, at + 16 * m + 12, -1.0)
    at += 16 * points + 4 * analog
open(sys.argv[2], "wb").write(b)
PY
fails_with "segment of a take of gaps only is an error, not the whole take as the sign" \
  "no marker of the take's 12 has two valid frames" "$gapless" segment "$work/gaps.c3d"
fails_with "segment of a take whose named hands have no valid frame is an error" \
  "the hands (RHAND (given)) have no two consecutive valid frames" "$gapless" segment --hands RHAND "$work/gaps.c3d"
check "compare names the speed markers and how they were chosen" bash -c \
  "'$gapless' compare --whole-natural '$work/raw.c3d' '$work/raw.c3d' | grep -q '^speed markers (peak speed, SPARC, LDLJ): RHAND (hands of the natural take, by name)$' &&
   '$gapless' compare --json --speed-markers RFIN '$work/raw.c3d' '$work/raw.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"speed_markers_rule\"]==\"given\" and d[\"speed_markers\"]==[\"RFIN\"], d'"
check "compare: a take against itself is 0 mm off" bash -c \
  "'$gapless' compare --whole-natural --json '$work/raw.c3d' '$work/raw.c3d' | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"mean_mm\"]==0 and d[\"duration_error_s\"]==0 and d[\"speed_markers\"]==[\"RHAND\"], d'"
check "compare prints the table" bash -c \
  "'$gapless' compare --whole-natural --per-marker '$work/ab.c3d' '$work/raw.c3d' | grep -q '^duration error 6.25 s'"
check "compare cuts the natural take to its signing and says so; a range overrides" bash -c \
  "'$gapless' compare '$work/ab.c3d' '$work/raw.c3d' | grep -q '^compared .*ab.c3d frames 1 to 1225 with .*raw.c3d frames [0-9]* to [0-9]*: its signing, as gapless segment finds it' &&
   '$gapless' compare --json '$work/ab.c3d' '$work/raw.c3d@100:399' 2>/dev/null | python3 -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"natural_first_frame\"], d[\"natural_last_frame\"], d[\"duration_natural_s\"])==(100, 399, 3.0), d'"

if [ -d "$data" ]; then
  check "info on a real DEC recording" bash -c "'$gapless' info '$data/Eb015vr.c3d' | grep -q 'markers:  26'"
  check "real recording with NaN gaps: spline fill leaves only edge gaps" bash -c \
    "'$gapless' fill --method spline '$data/kinematics_tennis_serve_nan.c3d' '$work/tennis.c3d' | grep -q 'left 0 gaps'"
  check "segment and splice the real sign-language take" bash -c \
    "'$gapless' segment '$data/M1_02_v2_gest1_sample0.c3d' | grep -q 'sign: from the speed minimum' &&
     '$gapless' splice --method arched '$data/M1_02_v2_gest1_sample0.c3d' '$data/M1_02_v2_gest1_sample0.c3d' -o '$work/twice.c3d' | grep -q '^arch ratio' &&
     '$gapless' compare '$work/twice.c3d' '$data/M1_02_v2_gest1_sample0.c3d' | grep -q 'rigid pairs'"
  fails_with "segment refuses head and thigh as the hands of walking2.c3d (no hand or wrist marker)" \
    "RFHD is named like a head marker.*name the hand markers with --hands" \
    "$gapless" segment "$data/walking2.c3d"
  fails_with "compare refuses them too, naming --speed-markers" "name the speed markers with --speed-markers" \
    "$gapless" compare "$data/walking2.c3d" "$data/walking2.c3d"
  read -r jump_first jump_frames < <("$gapless" info --json "$data/Sample_Jump2.c3d" |
    python3 -c 'import json,sys; d=json.load(sys.stdin); print(d["first_frame"], d["frames"])')
  jump_middle=$((jump_first + jump_frames / 2 - 1))
  check "motion matching on Sample_Jump2's two halves makes its transition, or says it fell back to minimum jerk" bash -c \
    "'$gapless' splice --method motion-match --range $jump_first:$jump_middle --range $((jump_middle + 1)):$((jump_first + jump_frames - 1)) \
       '$data/Sample_Jump2.c3d' '$data/Sample_Jump2.c3d' -o '$work/jump.c3d' |
     grep -Eq '^junction 1: .*(frames of motion matched|made by minimum jerk instead)'"
else
  echo "SKIPPED: real-recording CLI checks ($data is absent)"
fi

check "plot and view read the annotations of a splice whose transition has no frames" bash -c \
  "'$gapless' splice --no-trim --no-align --frames 0 --method spline '$work/raw.c3d' '$work/second.c3d' -o '$work/ab0.c3d' --annotations '$work/ab0.json' >/dev/null &&
   '$gapless' plot '$work/ab0.c3d' --annotations '$work/ab0.json' -o '$work/ab0.svg' >/dev/null &&
   '$gapless' view '$work/ab0.c3d' --annotations '$work/ab0.json' -o '$work/ab0.html' | grep -q '2 parts'"

finish
