#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Blender imports what the BVH writer (examples/bvh) writes, and sees what the codec's own forward
# kinematics says: the sample skeleton (gapless-bvh-sample: 19 joints, 5 end sites, 300 frames at
# 120 Hz, mm) is imported headless by Blender's importer (tests/blender/import_bvh.py, default
# axes, scale 0.001: mm to m) and compared joint by joint at three frames, to 0.1 mm.
# Usage: blender_test.sh GAPLESS_BVH_SAMPLE IMPORT_BVH_PY
# Without Blender: exit 77 (ctest: skipped), or a failure when GAPLESS_REQUIRE_BLENDER=1.
# BLENDER=/path/to/blender picks the program.
source "$(dirname "$0")/../cli/harness.sh" "$@" # the scratch folder, check, skip_without and finish
sample=$1 import_script=$2

check "the sample writes a BVH file and its expected positions" \
  bash -c "'$sample' '$work/sample.bvh' 0 150 299 >'$work/expected.json'"
check "the sample file announces its 300 frames" grep -q '^Frames: 300$' "$work/sample.bvh"

blender=${BLENDER-$(command -v blender)}
skip_without "$blender" blender GAPLESS_REQUIRE_BLENDER "the Blender import checks"

# Blender frames 1, 151 and 300 are the file's rows 0, 150 and 299 (the importer starts at frame 1).
started=$(date +%s%N)
timeout 300 "$blender" -b --factory-startup --python "$import_script" -- \
  "$work/sample.bvh" "$work/blender.json" 1 151 300 --scale 0.001 >"$work/blender.log" 2>&1
rc=$?
elapsed_ms=$(( ($(date +%s%N) - started) / 1000000 ))
if [ $rc -ne 0 ] || ! [ -s "$work/blender.json" ]; then
  failed=$((failed + 1))
  echo "FAILED: Blender did not import the file (exit $rc)"
  tail -n 30 "$work/blender.log"
  finish
  exit
fi
grep -q "patched its open()" "$work/blender.log" && grep "patched its open()" "$work/blender.log"
echo "blender took $((elapsed_ms / 1000)).$(printf %03d $((elapsed_ms % 1000))) s in all," \
     "the import $(python3 -c "import json,sys; print('%.3f' % json.load(open(sys.argv[1]))['import_seconds'])" \
     "$work/blender.json") s"

compare() { # compare NAME PYTHON: runs PYTHON with `blender` and `expected` (the two JSON files) loaded
  local name=$1 code=$2
  check "$name" python3 -c "
import json, sys
blender = json.load(open(sys.argv[1]))
expected = json.load(open(sys.argv[2]))
joints = expected['joints']
$code" "$work/blender.json" "$work/expected.json"
}

compare "one bone per ROOT/JOINT, named and ordered as in the file (end sites make no bone)" '
names = [j["name"] for j in joints if not j["end_site"]]
assert blender["bones"] == len(names) == 19, (blender["bones"], len(names))
assert blender["bone_names"] == names, (blender["bone_names"], names)'
compare "the action spans Blender frames 1 to 300 (the file has 300 rows)" '
assert expected["frames"] == 300, expected["frames"]
assert blender["frame_range"] == [1.0, 300.0], blender["frame_range"]
assert blender["scene_frame_range"][0] == 1 and blender["scene_frame_range"][1] >= 300, blender["scene_frame_range"]'
compare "the scene plays at the file's rate (fps / fps_base = 1 / Frame Time)" '
rate = blender["fps"] / blender["fps_base"]
assert blender["fps"] == 120 and abs(rate - 1 / expected["frame_time_s"]) < 1e-9, (blender["fps"], blender["fps_base"])'
compare "every joint at frames 1, 151, 300 where world_positions puts it, (x, y, z) -> (x, -z, y), to 0.1 mm" '
scale = blender["global_scale"]
worst = 0.0
for blender_frame, row in ((1, 0), (151, 150), (300, 299)):
    bones = {b["name"]: b for b in blender["frames"][str(blender_frame)]}
    for joint, (x, y, z) in zip(joints, expected["positions"][str(row)]):
        # a joint is its bone'"'"'s head; an end site is the tail of its parent'"'"'s bone
        got = bones[joints[joint["parent"]]["name"]]["tail"] if joint["end_site"] else bones[joint["name"]]["head"]
        want = (x * scale, -z * scale, y * scale)
        error_mm = max(abs(g - w) for g, w in zip(got, want)) / scale
        assert error_mm < 0.1, (blender_frame, joint["name"], got, want, error_mm)
        worst = max(worst, error_mm)
print("largest difference %.6f mm" % worst)'
grep -h "largest difference" "$work/out" 2>/dev/null

finish
