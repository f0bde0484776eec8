#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# examples/blender/render_bvh.py renders poses of a BVH file on the armature Blender's importer
# makes of it, headless (Cycles on the CPU), as docs/tutorial.md's figure is made: on the sample
# skeleton (gapless-bvh-sample: 19 joints, 300 frames), three poses side by side at a small size.
# Checked: the picture is written at the size asked, every bone of the file was drawn, the
# poses and labels asked for are the ones drawn, and the subject covers a plausible part of the
# picture (coloured pixels: the poses are coloured, floor, background and labels grey).
# Usage: render_test.sh GAPLESS_BVH_SAMPLE RENDER_BVH_PY
# Without Blender: exit 77 (ctest: skipped), or a failure when GAPLESS_REQUIRE_BLENDER=1.
source "$(dirname "$0")/../cli/harness.sh" "$@" # the scratch folder, check, skip_without and finish
sample=$1 render_script=$2

check "the sample writes a BVH file" bash -c "'$sample' '$work/sample.bvh' 0 >/dev/null"
blender=${BLENDER-$(command -v blender)}
skip_without "$blender" blender GAPLESS_REQUIRE_BLENDER "the Blender render checks"

check "Blender renders three poses of the sample to a PNG, headless" bash -c "
  timeout 300 '$blender' -b --factory-startup --python '$render_script' -- '$work/sample.bvh' '$work/poses.png' 1 151 300 \
    --labels 'start,middle,end' --size 480x200 --samples 4 --report '$work/report.json' >'$work/render.log' 2>&1 ||
    { tail -n 30 '$work/render.log'; exit 1; }
  grep -q '^render_bvh.py: wrote .*poses.png (3 poses of 19 bones' '$work/render.log'"
check "the picture is a PNG of the size asked" python3 -c "
import struct, sys
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', data[:8]
width, height = struct.unpack('>II', data[16:24])
assert (width, height) == (480, 200), (width, height)" "$work/poses.png"
check "every bone drawn, the poses and labels asked for, the subject in the picture" python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
assert r['bones'] == 19, r['bones']
assert r['frames'] == [1, 151, 300] and r['labels'] == ['start', 'middle', 'end'], (r['frames'], r['labels'])
assert r['size'] == [480, 200], r['size']
assert 0.005 < r['subject_fraction'] < 0.5, r['subject_fraction']
print('subject %.1f %% of the picture, rendered in %.1f s' % (100 * r['subject_fraction'], r['render_seconds']))" "$work/report.json"
grep -h "subject" "$work/out" 2>/dev/null
check "a wrong count of labels is refused with a message, and nothing is rendered" bash -c "
  '$blender' -b --factory-startup --python '$render_script' -- '$work/sample.bvh' '$work/never.png' 1 2 --labels one >'$work/bad.log' 2>&1
  grep -q 'render_bvh.py: 1 labels for 2 frames' '$work/bad.log' && ! [ -e '$work/never.png' ]"

finish
