#!/usr/bin/env bash
# gapless skeleton and gapless bvh as a new user runs them: on the synthetic signer (thesis-41)
# calibrate, write and read the template back (the example file examples/templates/thesis-41.json
# is what --write-template writes), write BVH from a calibration and from the skeleton file
# (the same bytes), check the file's layout, and compare --print-joints with Blender's own import
# of the file (to 0.1 mm; skipped visibly without Blender unless GAPLESS_REQUIRE_BLENDER=1); on
# the shared sign-language take M1_02_v2_gest1_sample0 with full-body-fingers-83 (skipped
# visibly without the recordings; both in the release half only, GAPLESS_QUICK=1 leaves them out);
# a template proposed from the take's rigid clusters (--template proposed, and when no built-in
# template fits); and the refusals: template markers missing, unknown template, malformed template files, output = input, a truncated C3D.
# Usage: skeleton_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
source "$(dirname "$0")/harness.sh" "$@"
root=$(cd "$(dirname "$0")/../.." && pwd)
import_script=$root/tests/blender/import_bvh.py
skipped=()

"$gapless" synth "$work/synth" >/dev/null || { echo "FAILED: gapless synth"; echo "0 passed, 1 failed"; exit 1; }
take=$work/synth/cat.c3d # 380 frames at 100 Hz, first frame 1

# timed NAME COMMAND...: check, and print how long it took.
timed() {
  local name=$1; shift
  local started; started=$(date +%s%N)
  check "$name" "$@"
  local ms=$(( ($(date +%s%N) - started) / 1000000 ))
  echo "  $name: $((ms / 1000)).$(printf %03d $((ms % 1000))) s"
}

# --- skeleton on the synthetic signer ---------------------------------------------------------
timed "skeleton chooses thesis-41 and writes the calibration" \
  bash -c "'$gapless' skeleton '$take' -o '$work/cat.skeleton.json' >'$work/skeleton.txt'"
check "the summary names the template, the residual and what decided the joints" bash -c "
  grep -q '^template: thesis-41 (its 41 markers are all in the take)' '$work/skeleton.txt' &&
  grep -q '^calibrated thesis-41 to .*: 19 joints, 41 markers, reference frame' '$work/skeleton.txt' &&
  grep -q '^marker RMS .* mm with the first estimate, .* mm after' '$work/skeleton.txt' &&
  grep -q '^functional fits: ' '$work/skeleton.txt' && grep -q '^template rules: ' '$work/skeleton.txt' &&
  grep -q '^wrote $work/cat.skeleton.json' '$work/skeleton.txt'"
check "the skeleton file holds the body and the whole calibration report" python3 -c "
import json, math, sys
d = json.load(open(sys.argv[1]))
assert d['format'] == 'gapless skeleton 1' and d['source'] == 'cat.c3d', d['format']
s, c = d['skeleton'], d['calibration']
assert s['name'] == 'thesis-41' and s['units'] == 'mm'
assert len(s['joints']) == 19 and len(s['markers']) == 41, (len(s['joints']), len(s['markers']))
names = [j['name'] for j in s['joints']]
assert s['joints'][0]['parent'] is None and s['joints'][0]['kind'] == 'free'
for j in s['joints'][1:]:
    assert names.index(j['parent']) < names.index(j['name']), j
    assert len(j['offset_mm']) == 3 and all(math.isfinite(v) for v in j['offset_mm'])
    assert len(j['axes']) == {'hinge': 1, 'saddle': 2}.get(j['kind'], 0), j
    assert j['limits_deg'] == []
for m in s['markers']:
    assert m['segment'] in names and len(m['offset_mm']) == 3
assert len(c['joints']) == 19 and len(c['markers']) == 41
for j in c['joints']:
    assert set(j) == {'joint', 'decided_by', 'method', 'frames', 'rms_mm', 'condition', 'declined', 'refined_mm'}, j
    assert j['decided_by'] in ('functional', 'rule', 'root'), j
assert sum(j['decided_by'] == 'functional' for j in c['joints']) >= 3
for m in c['markers']:
    assert m['frames'] > 0 and m['rms_mm'] < 10, m
assert c['rms_mm'] <= c['first_rms_mm'] and c['rms_mm'] < 3, (c['first_rms_mm'], c['rms_mm'])
assert c['reference_frame'] == c['reference_row'] + 1 and c['frames_used'] > 100 and c['rounds'] >= 1
assert d['template']['name'] == 'thesis-41'
" "$work/cat.skeleton.json"

# --- templates as files ----------------------------------------------------------------------
check "--write-template writes the built-in template without calibrating" bash -c "
  '$gapless' skeleton --template thesis-41 --write-template '$work/thesis-41.json' | grep -q 'wrote template thesis-41 (19 segments, 41 markers)'"
check "what it writes is examples/templates/thesis-41.json, byte for byte" cmp "$work/thesis-41.json" "$root/examples/templates/thesis-41.json"
check "a template file read and written again is the same file" bash -c "
  '$gapless' skeleton --template '$root/examples/templates/thesis-41.json' --write-template '$work/again.json' >/dev/null &&
  cmp '$work/again.json' '$work/thesis-41.json'"
check "the template chosen for a take is the one --write-template writes for it" bash -c "
  '$gapless' skeleton '$take' --write-template '$work/chosen.json' >/dev/null && cmp '$work/chosen.json' '$work/thesis-41.json'"
check "calibrating with the template file gives the built-in's skeleton" bash -c "
  '$gapless' skeleton '$take' --template '$work/thesis-41.json' -o '$work/from-file.json' >/dev/null &&
  python3 -c 'import json, sys; a, b = (json.load(open(f)) for f in sys.argv[1:]); assert a[\"skeleton\"] == b[\"skeleton\"]' \
    '$work/from-file.json' '$work/cat.skeleton.json'"
check "an edited template is followed (the right shoulder's sphere fit turned off: its rule decides)" bash -c "
  python3 -c '
import json, sys
t = json.load(open(sys.argv[1])); t[\"name\"] = \"edited\"
for s in t[\"segments\"]:
    if s[\"name\"] == \"RightUpperArm\": s[\"functional\"] = False
json.dump(t, open(sys.argv[2], \"w\"), indent=2)' '$work/thesis-41.json' '$work/edited.json' &&
  '$gapless' skeleton '$take' --template '$work/edited.json' -o '$work/edited.skeleton.json' >/dev/null &&
  python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))
assert c[\"skeleton\"][\"name\"] == \"edited\"
arm = {j[\"joint\"]: j for j in c[\"calibration\"][\"joints\"]}
assert arm[\"RightUpperArm\"][\"decided_by\"] == \"rule\" and arm[\"RightUpperArm\"][\"method\"] == \"markers RSHO\", arm[\"RightUpperArm\"]
assert arm[\"LeftUpperArm\"][\"method\"] == \"sphere fit\", arm[\"LeftUpperArm\"]' '$work/edited.skeleton.json'"
check "--reference-frame sets the reference pose (the file's frame numbers)" bash -c "
  '$gapless' skeleton '$take' --reference-frame 3 -o '$work/ref3.json' | grep -q 'reference frame 3 (row 2)'"

# --- bvh on the synthetic signer -------------------------------------------------------------
timed "bvh calibrates, solves every frame and writes the file" \
  bash -c "'$gapless' bvh '$take' -o '$work/cat.bvh' --print-joints 1,190,380 >'$work/bvh.txt'"
check "the summary gives the residual per frame and per segment" bash -c "
  grep -q '^wrote $work/cat.bvh: 30 joints (end sites included), 60 channels, 380 frames at 100 Hz, mm, Y up (lab +z up)' '$work/bvh.txt' &&
  grep -q '^marker residual RMS per frame: median .* mm, largest .* mm (frame [0-9]*)' '$work/bvh.txt' &&
  grep -q '^  RightHand ' '$work/bvh.txt' && grep -q '^joint positions at frame 190 (BVH row 189, Blender frame 190), mm' '$work/bvh.txt'"
check "the per-frame residual is small on the synthetic signer" python3 -c "
import re, sys
text = open(sys.argv[1]).read()
median, largest = map(float, re.search(r'median ([0-9.]+) mm, largest ([0-9.]+) mm', text).groups())
assert median < 3 and largest < 25, (median, largest)" "$work/bvh.txt"
check "the file: Biovision's channel order, root OFFSET 0, 380 rows of 60 values, frame time 0.01 s" python3 -c "
import sys
lines = open(sys.argv[1]).read().split('\n')
assert lines[0] == 'HIERARCHY' and lines[1] == 'ROOT Thorax', lines[:2]
assert lines[3].strip() == 'OFFSET 0.000000 0.000000 0.000000', lines[3]
assert lines[4].strip() == 'CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation', lines[4]
joints = [l for l in lines if l.strip().startswith('CHANNELS 3')]
assert all(l.strip() == 'CHANNELS 3 Zrotation Xrotation Yrotation' for l in joints) and len(joints) == 18
at = lines.index('MOTION')
assert lines[at + 1] == 'Frames: 380' and lines[at + 2] == 'Frame Time: 0.01', lines[at + 1:at + 3]
rows = [l for l in lines[at + 3:] if l]
assert len(rows) == 380 and all(len(r.split()) == 60 for r in rows)
" "$work/cat.bvh"
check "bvh --skeleton (the calibration gapless skeleton wrote) writes the same file" bash -c "
  '$gapless' bvh '$take' --skeleton '$work/cat.skeleton.json' -o '$work/from-skeleton.bvh' >'$work/bvh2.txt' &&
  grep -q '^skeleton: thesis-41 from ' '$work/bvh2.txt' && cmp '$work/from-skeleton.bvh' '$work/cat.bvh'"
check "--units m writes metres" bash -c "
  '$gapless' bvh '$take' --skeleton '$work/cat.skeleton.json' --units m -o '$work/metres.bvh' | grep -q ', m, Y up' &&
  python3 -c '
import sys
mm, m = (open(f).read().split(\"\\n\") for f in sys.argv[1:])
a, b = mm[mm.index(\"MOTION\") + 3].split(), m[m.index(\"MOTION\") + 3].split()
assert abs(float(a[1]) / 1000 - float(b[1])) < 1e-6, (a[1], b[1])' '$work/cat.bvh' '$work/metres.bvh'"

# blender_compare BVH PRINTED LABEL FRAME...: Blender imports BVH (scale 0.001) and its bones'
# heads (joints) and tails (end sites) at the Blender FRAMEs match the --print-joints output
# PRINTED, (x, y, z) -> (x, -z, y), to 0.1 mm.
blender=${BLENDER-$(command -v blender)}
have_blender=1
if [ -z "$blender" ] || ! [ -x "$(command -v "$blender")" ]; then
  have_blender=0
  if [ "${GAPLESS_REQUIRE_BLENDER:-0}" = 1 ]; then failed=$((failed + 1)); echo "FAILED: blender not installed"; fi
fi
blender_compare() {
  local bvh=$1 printed=$2 label=$3; shift 3
  if [ "${GAPLESS_QUICK:-0}" = 1 ]; then # Blender gains nothing from the sanitizers (as bvh_blender)
    echo "note: Blender's import of the $label file is checked in the release half only (GAPLESS_QUICK=1)"
    return
  fi
  if [ $have_blender = 0 ]; then skipped+=("Blender's import of the $label file (blender not installed)"); return; fi
  timeout 300 "$blender" -b --factory-startup --python "$import_script" -- "$bvh" "$work/blender.json" "$@" --scale 0.001 \
    >"$work/blender.log" 2>&1
  check "Blender imports the $label file and puts every joint where --print-joints says, to 0.1 mm" python3 -c "
import json, re, sys
blender = json.load(open(sys.argv[1]))
expected, frame = {}, None
for line in open(sys.argv[2]):
    m = re.match(r'joint positions at frame -?[0-9]+ \(BVH row [0-9]+, Blender frame ([0-9]+)\)', line)
    if m:
        frame = m.group(1); expected[frame] = []
    elif frame and line.startswith('  ') and len(line.split()) == 4:
        name, x, y, z = line.split(); expected[frame].append((name, float(x), float(y), float(z)))
    else:
        frame = None
assert sorted(expected) == sorted(blender['frames']), (sorted(expected), sorted(blender['frames']))
worst = 0
for f, joints in expected.items():
    bones = {b['name']: b for b in blender['frames'][f]}
    for name, x, y, z in joints:
        got = bones[name[:-4]]['tail'] if name.endswith('_end') else bones[name]['head']
        want = (x * 0.001, -z * 0.001, y * 0.001)
        error = max(abs(g - w) for g, w in zip(got, want)) * 1000
        assert error < 0.1, (f, name, got, want, error)
        worst = max(worst, error)
print('%d joints at %d frames, largest difference %.6f mm' % (len(joints), len(expected), worst))
" "$work/blender.json" "$printed"
  grep -h "largest difference" "$work/out" | sed 's/^/  Blender: /'
}
blender_compare "$work/cat.bvh" "$work/bvh.txt" "synthetic signer's" 1 190 380

# --- the shared sign-language take ----------------------------------------------------------
m1=$data/M1_02_v2_gest1_sample0.c3d
if [ "${GAPLESS_QUICK:-0}" = 1 ]; then
  # Under the sanitizers its calibration (83 markers) takes minutes; the release half runs it.
  echo "note: the M1_02 checks run in the release half only (GAPLESS_QUICK=1)"
elif [ -f "$m1" ]; then
  timed "M1_02: skeleton with full-body-fingers-83" bash -c "
    '$gapless' skeleton '$m1' --template full-body-fingers-83 -o '$work/m1.skeleton.json' >'$work/m1.txt' &&
    grep -q '^calibrated full-body-fingers-83 to .*: 37 joints, 83 markers' '$work/m1.txt'"
  check "M1_02: the default template is full-body-fingers-83" bash -c "
    '$gapless' skeleton '$m1' --write-template '$work/m1.template.json' | grep -q '^template: full-body-fingers-83'"
  check "M1_02: calibration residual within a few millimetres" python3 -c "
import json, sys
c = json.load(open(sys.argv[1]))['calibration']
assert c['rms_mm'] < 8 and c['reference_frame'] >= 995, (c['rms_mm'], c['reference_frame'])" "$work/m1.skeleton.json"
  timed "M1_02: bvh from the skeleton file" bash -c "
    '$gapless' bvh '$m1' --skeleton '$work/m1.skeleton.json' -o '$work/m1.bvh' --print-joints 995,1200,1382 >'$work/m1.bvh.txt' &&
    grep -q '388 frames at 120 Hz' '$work/m1.bvh.txt' && grep -q '^Frames: 388$' '$work/m1.bvh'"
  blender_compare "$work/m1.bvh" "$work/m1.bvh.txt" "M1_02" 1 206 388
else
  skipped+=("the M1_02 checks (the shared recordings are absent: $data)")
fi

# --- a template proposed from the take's rigid clusters ---------------------------------------
check "--template proposed: the report on stderr, the proposal written as a template file" bash -c "
  '$gapless' skeleton '$take' --template proposed --write-template '$work/proposed.json' >'$work/proposed.txt' 2>'$work/proposed.err' &&
  grep -q '^proposed a template from [0-9]* rigid clusters of 41 markers' '$work/proposed.err' &&
  grep -q '^clusters:' '$work/proposed.err' && grep -q '^joints:' '$work/proposed.err' &&
  grep -q 'left and right may be swapped: check them' '$work/proposed.err' &&
  grep -q '^wrote template proposed (.* segments, 41 markers) to $work/proposed.json' '$work/proposed.txt'"
check "the proposal is a tree of the take's markers: a free root first, balls and saddles (links) after their parents" python3 -c "
import json, sys
t = json.load(open(sys.argv[1]))
assert t['name'] == 'proposed', t['name']
s = t['segments']
assert s[0]['kind'] == 'free' and s[0]['parent'] == '', s[0]
names = [x['name'] for x in s]
for x in s[1:]:
    assert names.index(x['parent']) < names.index(x['name']) and x['kind'] in ('ball', 'saddle'), x
    assert len(x['axes']) == (2 if x['kind'] == 'saddle' else 0) and len(x['centre']) == 1, x
markers = [m for x in s for m in x['markers']]
assert len(markers) == len(set(markers)) == 41, len(markers)" "$work/proposed.json"
timed "the proposal written out calibrates as --template FILE.json" bash -c "
  '$gapless' skeleton '$take' --template '$work/proposed.json' -o '$work/proposed.skeleton.json' >'$work/proposed.cal.txt' &&
  grep -q '^calibrated proposed to .*: .* joints, 41 markers' '$work/proposed.cal.txt'"
"$demo_clip" "$work/demo.c3d" >/dev/null
check "no built-in template fits: one is proposed, with a note saying what each built-in one lacks" bash -c "
  '$gapless' skeleton '$work/demo.c3d' --write-template '$work/demo.proposed.json' >'$work/demo.txt' 2>'$work/demo.err' &&
  grep -q '^note: no built-in template fits .*demo.c3d.*thesis-41 lacks .* of its 41 markers.*proposed a template from [0-9]* rigid clusters .*check it, edit it: .*--write-template FILE.json' '$work/demo.err' &&
  grep -q '^wrote template proposed' '$work/demo.txt' && [ -s '$work/demo.proposed.json' ]"

# --- refusals -------------------------------------------------------------------------------
# refused NAME TEXT COMMAND...: exit 1, "gapless: error:" and TEXT on stderr, no output file.
refused() {
  local name=$1 text=$2; shift 2
  fails_with "$name" "$text" "$@"
  [ ! -e "$work/never.json" ] && [ ! -e "$work/never.bvh" ] || { failed=$((failed + 1)); echo "FAILED: $name wrote a file"; }
  grep -q '^gapless: error: ' "$work/err" || { failed=$((failed + 1)); echo "FAILED: $name: no 'gapless: error:' line"; }
}
sha256sum "$take" "$work/edited.json" "$work/cat.skeleton.json" >"$work/before.sha256"
refused "template markers missing: named, with what to do" \
  "the take has no marker LFWT, LMWT, LBWT, RFWT, RMWT, RBWT, ARIEL, LBHD.* of template 'full-body-fingers-83'; choose a template for this marker set, or write one (gapless skeleton --write-template FILE.json" \
  "$gapless" skeleton "$take" --template full-body-fingers-83 -o "$work/never.json"
refused "--template proposed without a take to propose from" "--template proposed needs IN.c3d, the take to propose a template from" \
  "$gapless" skeleton --template proposed --write-template "$work/never.json"
refused "unknown template" '--template "thesis-42" is neither a built-in template (thesis-41, full-body-fingers-83' \
  "$gapless" skeleton "$take" --template thesis-42 -o "$work/never.json"
refused "a template file that does not exist" "cannot read the template \"$work/absent.json\": no such file" \
  "$gapless" skeleton "$take" --template "$work/absent.json" -o "$work/never.json"
printf '{\n  "name": "broken",\n  "segments": [\n    {"name": "Thorax",, }\n  ]\n}\n' >"$work/syntax.json"
refused "a template that is not JSON: its line and column" "template \"$work/syntax.json\" is not valid JSON (the error is at line 4, column 23)" \
  "$gapless" skeleton "$take" --template "$work/syntax.json" -o "$work/never.json"
python3 -c "
import json, sys
t = json.load(open(sys.argv[1]))
t['segments'][3]['axes'] = [[1, 0]]
json.dump(t, open(sys.argv[2], 'w'))
t = json.load(open(sys.argv[1])); t['segments'][0]['marker'] = t['segments'][0].pop('markers')
json.dump(t, open(sys.argv[3], 'w'))
t = json.load(open(sys.argv[1])); t['segments'][2]['parent'] = 'Neck'
json.dump(t, open(sys.argv[4], 'w'))" "$work/thesis-41.json" "$work/axes.json" "$work/typo.json" "$work/parent.json"
refused "a malformed axis: the segment, the field and what was expected" \
  "template $work/axes.json: segment 4 \"RightUpperArm\": \"axes\": must be an array of directions in body axes, \[x, y, z\] (three numbers), got \[1,0\]" \
  "$gapless" skeleton "$take" --template "$work/axes.json" -o "$work/never.json"
refused "a misspelt field is refused, with the fields there are" \
  "segment 1 \"Thorax\": unknown field \"marker\"; expected name, parent, kind, markers" \
  "$gapless" skeleton "$take" --template "$work/typo.json" -o "$work/never.json"
refused "a parent that is no segment before it" "segment 'Jaw' has parent 'Neck', which is not a segment listed before it" \
  "$gapless" skeleton "$take" --template "$work/parent.json" -o "$work/never.json"
refused "skeleton: output = input" 'refusing to overwrite the input file' "$gapless" skeleton "$take" -o "$take"
refused "skeleton --write-template over its own --template file" 'refusing to overwrite the input file' \
  "$gapless" skeleton --template "$work/edited.json" --write-template "$work/edited.json"
refused "bvh: output = input" 'refusing to overwrite the input file' "$gapless" bvh "$take" -o "$take"
refused "bvh: output = the skeleton file" 'refusing to overwrite the input file' \
  "$gapless" bvh "$take" --skeleton "$work/cat.skeleton.json" -o "$work/cat.skeleton.json"
check "the files the refusals named as outputs are untouched" bash -c "sha256sum '$take' '$work/edited.json' '$work/cat.skeleton.json' |
  cmp - '$work/before.sha256'"
head -c 4000 "$take" >"$work/truncated.c3d"
refused "skeleton: a truncated C3D" "truncated.c3d" "$gapless" skeleton "$work/truncated.c3d" -o "$work/never.json"
refused "bvh: a truncated C3D" "truncated.c3d" "$gapless" bvh "$work/truncated.c3d" -o "$work/never.bvh"
fails_with "bvh --skeleton and --template together" "excludes" \
  "$gapless" bvh "$take" --skeleton "$work/cat.skeleton.json" --template thesis-41 -o "$work/never.bvh"
refused "bvh --skeleton of a file gapless skeleton did not write" "is not a file that gapless skeleton wrote" \
  "$gapless" bvh "$take" --skeleton "$work/thesis-41.json" -o "$work/never.bvh"
refused "bvh --print-joints outside the take" '--print-joints: frame 400 is not a frame of ".*" (frames 1 to 380)' \
  "$gapless" bvh "$take" -o "$work/never.bvh" --print-joints 1,400
refused "skeleton --reference-frame outside the take" '--reference-frame 0 is not a frame of ".*" (frames 1 to 380)' \
  "$gapless" skeleton "$take" --reference-frame 0 -o "$work/never.json"
refused "skeleton without -o or --write-template" 'give -o SKELETON.json to calibrate, or --write-template FILE.json' \
  "$gapless" skeleton "$take"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ] || exit 1
# Like blender_test.sh: what could not run is said, and the test counts as skipped (77).
if [ ${#skipped[@]} -gt 0 ]; then
  for s in "${skipped[@]}"; do echo "SKIPPED: $s"; done
  exit 77
fi
