#!/usr/bin/env bash
# End-to-end tests of `gapless synth` (the synthetic signer's takes and their ground truth)
# and `gapless demo` (the whole pipeline on them).
# Usage: synth_demo_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
source "$(dirname "$0")/harness.sh" "$@"
py=python3

check "synth writes 13 takes with their ground truth" bash -c \
  "'$gapless' synth '$work/s1' --seed 4 >/dev/null && [ \$(ls '$work/s1'/*.truth.c3d | wc -l) -eq 13 ] &&
   [ -f '$work/s1/cat-black.c3d' ] && [ -f '$work/s1/strangers.truth.json' ] && [ -f '$work/s1/session.json' ]"
check "synth: the same seed writes the same bytes, another seed other takes" bash -c \
  "'$gapless' synth '$work/s2' --seed 4 >/dev/null && '$gapless' synth '$work/s3' --seed 5 >/dev/null &&
   cmp -s '$work/s1/cat-black.c3d' '$work/s2/cat-black.c3d' && ! cmp -s '$work/s1/cat-black.c3d' '$work/s3/cat-black.c3d'"
check "synth: the truth's gaps are the raw take's gaps, the truth take has none" bash -c \
  "'$gapless' info --json '$work/s1/table-wooden.c3d' > '$work/raw.json' &&
   '$gapless' info --json '$work/s1/table-wooden.truth.c3d' > '$work/truth.json' &&
   $py -c 'import json,sys
t=json.load(open(\"$work/s1/table-wooden.truth.json\")); r=json.load(open(\"$work/raw.json\")); c=json.load(open(\"$work/truth.json\"))
missing=sum(g[\"last_frame\"]-g[\"first_frame\"]+1 for g in t[\"gaps\"])
assert r[\"total_missing_frames\"]==missing, (r[\"total_missing_frames\"], missing)
assert c[\"total_missing_frames\"]==0
assert [p[\"what\"] for p in t[\"parts\"]]==[\"table\",\"transition\",\"wooden\"], t[\"parts\"]
assert t[\"lab\"][\"floor_z_mm\"]==-700 and abs(abs(t[\"lab\"][\"heading_deg\"])-25)<1e-9
assert r[\"markers\"]==41 and not any(m[\"name\"] in (\"LASI\",\"RASI\") for m in r[\"gap_report\"])'"

check "demo runs the pipeline and prints the table" bash -c \
  "'$gapless' demo '$work/demo' --seed 2 --methods spline,minimum-jerk > '$work/demo.txt' &&
   grep -q '^spline ' '$work/demo.txt' && grep -q '^minimum-jerk ' '$work/demo.txt' && grep -q '^\[segment\]' '$work/demo.txt'"
check "demo: report with every pair and method; repair and segmentation close to the truth" $py -c "
import json, os
d = json.load(open('$work/demo/report.json'))
assert len(d['results']) == 12, len(d['results'])
assert {r['method'] for r in d['results']} == {'spline', 'minimum-jerk'}
for r in d['results']:
    assert os.path.exists(r['spliced']), r
    assert 0 < r['mean_mm'] < 100, r
    assert r['transition_frames'] > 0, r
for r in d['repair']:
    assert r['left_gaps'] == 0 and r['error_mean_mm'] < 2, r
for s in d['segmentation']:
    assert abs(s['found']['first_frame'] - s['truth_first_frame']) <= 8, s
    assert abs(s['found']['last_frame'] - s['truth_last_frame']) <= 8, s
"
check "demo: the spliced sentences are readable C3D, annotated" bash -c \
  "'$gapless' info '$work/demo/spliced/cat-black.spline.c3d' >/dev/null &&
   $py -c 'import json; a=json.load(open(\"$work/demo/spliced/cat-black.spline.json\")); assert [p[\"kind\"] for p in a[\"parts\"]]==[\"sign\",\"transition\",\"sign\"], a[\"parts\"]'"
check "demo: figures of every pair spliced vs natural, and of a repair, as SVG" bash -c \
  "[ \$(ls '$work/demo/figures'/*.svg | wc -l) -eq 13 ] &&
   $py -c 'import xml.etree.ElementTree as E; r=E.parse(\"$work/demo/figures/cat-black.trajectories.svg\").getroot(); assert r.tag.endswith(\"svg\")' &&
   grep -q 'transition 1' '$work/demo/figures/table-wooden.trajectories.svg' && [ -f '$work/demo/natural/cat-black.c3d' ]"
check "demo: a self-contained player of every pair, spliced beside natural" bash -c \
  "[ \$(ls '$work/demo/players'/*.html | wc -l) -eq 6 ] && grep -q 'spliced (spline)' '$work/demo/players/cat-black.html' &&
   ! grep -Eq '(src|href)=\"?https?:' '$work/demo/players/cat-black.html'"
check "demo --methods with a rotation-space one: its rows, and every spliced sentence as BVH" bash -c \
  "'$gapless' demo '$work/rdemo' --seed 2 --methods spline,rotation-squad > '$work/rdemo.txt' &&
   grep -q '^rotation-squad ' '$work/rdemo.txt' && grep -q '^\[skeleton\] thesis-41 calibrated on ' '$work/rdemo.txt' &&
   [ \$(ls '$work/rdemo/bvh'/*.bvh | wc -l) -eq 12 ] &&
   $py -c 'import json,re
d=json.load(open(\"$work/rdemo/report.json\"))
assert {r[\"method\"] for r in d[\"results\"]}=={\"spline\",\"rotation-squad\"}
for r in d[\"results\"]:
    assert 0 < r[\"mean_mm\"] < 100, r
    b=open(r[\"spliced\"].replace(\"/spliced/\",\"/bvh/\").replace(\".c3d\",\".bvh\")).read()
    assert b.startswith(\"HIERARCHY\") and \"MOTION\" in b, r
    a=json.load(open(r[\"spliced\"].replace(\".c3d\",\".json\")))
    frames=int(re.search(r\"Frames:\\s*(\\d+)\", b).group(1))
    assert frames==len(a[\"sources\"]), (frames, len(a[\"sources\"]))'"
check "splice --space rotation: a skeleton calibrated to the first take, the transition by squad in rotation space" bash -c \
  "'$gapless' splice --space rotation --method squad '$work/rdemo/clean/cat.c3d' '$work/rdemo/clean/black.c3d' -o '$work/cb.c3d' \
     --annotations '$work/cb.json' > '$work/cb.txt' &&
   grep -q '^skeleton: thesis-41 calibrated on .*cat.c3d: 19 joints, 41 markers' '$work/cb.txt' &&
   grep -q '^junction 1: .* frames of squad in rotation space$' '$work/cb.txt' &&
   $py -c 'import json; a=json.load(open(\"$work/cb.json\")); assert a[\"space\"]==\"rotation\" and a[\"method\"]==\"squad\", a'"
check "splice --space rotation --method euler-zxy and auto run" bash -c \
  "'$gapless' splice --space rotation --method euler-zxy '$work/rdemo/clean/cat.c3d' '$work/rdemo/clean/black.c3d' -o '$work/cbe.c3d' |
     grep -q 'frames of Euler lerp in rotation space' &&
   '$gapless' splice --space rotation --method auto '$work/rdemo/clean/cat.c3d' '$work/rdemo/clean/black.c3d' -o '$work/cba.c3d' |
     grep -q 'frames of auto'"
fails_with "splice: a rotation-space method needs --space rotation" "add --space rotation" \
  "$gapless" splice --method c2 "$work/rdemo/clean/cat.c3d" "$work/rdemo/clean/black.c3d" -o "$work/x.c3d"
fails_with "splice --space rotation refuses a marker-space method" "not a method in rotation space" \
  "$gapless" splice --space rotation --method spline "$work/rdemo/clean/cat.c3d" "$work/rdemo/clean/black.c3d" -o "$work/x.c3d"
fails_with "splice --template needs --space rotation" "only used with --space rotation" \
  "$gapless" splice --template thesis-41 "$work/rdemo/clean/cat.c3d" "$work/rdemo/clean/black.c3d" -o "$work/x.c3d"
fails_with "splice --space rotation --rigid is refused" "rigid already" \
  "$gapless" splice --space rotation --method c2 --rigid "$work/rdemo/clean/cat.c3d" "$work/rdemo/clean/black.c3d" -o "$work/x.c3d"
fails_with "demo refuses an unknown method" "unknown method" "$gapless" demo "$work/bad" --methods spline,nope
fails_with "synth needs a folder" "OUTDIR" "$gapless" synth

finish
