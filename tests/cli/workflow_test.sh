#!/usr/bin/env bash
# End-to-end tests of the sign workflow's editing commands: frame ranges (IN.c3d@FIRST:LAST) on
# every command that reads a take, `gapless trim`, `gapless resample`, `gapless edit`, `segment --all` and
# `gapless split` (several signs per take), `info --gaps`, `fill --dry-run`, and the
# C3D events that splice writes (read back by tests/cli/c3d_events.py, a reader written apart
# from the tool's).
# Usage: workflow_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
source "$(dirname "$0")/harness.sh" "$@"
events_py="$(dirname "$0")/c3d_events.py"
py=python3

"$gapless" synth "$work/s" --seed 3 >/dev/null || { echo "FAILED: synth"; exit 1; }
s=$work/s

# --- ranges ------------------------------------------------------------------------------
check "info of FILE@FIRST:LAST describes only those frames, and says so on stderr" bash -c \
  "'$gapless' info --json '$s/cat.c3d@50:149' 2>'$work/note' | $py -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"first_frame\"], d[\"frames\"])==(50, 100), d' &&
   grep -q 'cat.c3d@50:149: frames 50 to 149 (100 of ' '$work/note'"
check "a range may leave out either end" bash -c \
  "n=\$('$gapless' info --json '$s/cat.c3d' | $py -c 'import json,sys; print(json.load(sys.stdin)[\"frames\"])') &&
   '$gapless' info --json '$s/cat.c3d@100:' 2>/dev/null | $py -c \"import json,sys; d=json.load(sys.stdin); assert (d['first_frame'], d['frames'])==(100, \$n-99), d\" &&
   '$gapless' info --json '$s/cat.c3d@:10' 2>/dev/null | $py -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"first_frame\"], d[\"frames\"])==(1, 10), d'"
fails_with "a range outside the file names the frames it has" 'frames 1:5000 are not inside .*cat.c3d.s frames 1:' \
  "$gapless" info "$s/cat.c3d@1:5000"
fails_with "a reversed range is refused" "is reversed: the first frame 200 is after the last 100" "$gapless" info "$s/cat.c3d@200:100"
fails_with "a range that is not numbers is refused" "is not FIRST:LAST (the file.s frame numbers, whole numbers" "$gapless" info "$s/cat.c3d@a:b"
fails_with "a missing file with a range is a missing file" 'cannot read ".*absent.c3d": no such file' "$gapless" info "$s/absent.c3d@1:10"
check "a file whose name holds '@' is that file" bash -c \
  "cp '$s/cat.c3d' '$work/take@1:2.c3d' && '$gapless' info --json '$work/take@1:2.c3d' | $py -c 'import json,sys; assert json.load(sys.stdin)[\"first_frame\"]==1'"
fails_with "an output is never the input, range or not" "refusing to overwrite the input file" \
  "$gapless" fill --method linear "$s/cat.c3d@1:100" "$s/cat.c3d"
check "fill, filter, segment and plot read a range too" bash -c \
  "'$gapless' fill --method pchip '$s/cat.c3d@20:220' '$work/f.c3d' >/dev/null 2>&1 &&
   '$gapless' info --json '$work/f.c3d' | $py -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"first_frame\"], d[\"frames\"])==(20, 201), d' &&
   '$gapless' filter --lowpass 8 '$s/cat.c3d@20:220' '$work/l.c3d' >/dev/null 2>&1 &&
   '$gapless' segment --json '$s/cat.c3d@100:300' 2>/dev/null | $py -c 'import json,sys; d=json.load(sys.stdin); assert 100 <= d[\"first_frame\"] <= d[\"last_frame\"] <= 300, d' &&
   '$gapless' plot '$s/cat.c3d@100:300' -o '$work/p.svg' >/dev/null 2>&1 && [ -s '$work/p.svg' ]"

# --- trim --------------------------------------------------------------------------------
check "trim --range keeps those frames with their numbers" bash -c \
  "'$gapless' trim '$s/cat.c3d' '$work/t.c3d' --range 30:129 | grep -q '^kept frames 30 to 129 (100 of ' &&
   '$gapless' info --json '$work/t.c3d' | $py -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"first_frame\"], d[\"frames\"])==(30, 100), d'"
check "trim IN@FIRST:LAST is trim --range, byte for byte" bash -c \
  "'$gapless' trim '$s/cat.c3d@30:129' '$work/t2.c3d' >/dev/null 2>&1 && cmp -s '$work/t.c3d' '$work/t2.c3d'"
check "trim --sign keeps segment's sign and the context asked for" bash -c \
  "read -r a b < <('$gapless' segment --json '$s/black.c3d' | $py -c 'import json,sys; d=json.load(sys.stdin); print(d[\"first_frame\"], d[\"last_frame\"])') &&
   '$gapless' trim --sign --context 5 '$s/black.c3d' '$work/sign.c3d' | grep -q \"^kept frames \$((a - 5)) to \$((b + 5)) \" &&
   '$gapless' info --json '$work/sign.c3d' | $py -c \"import json,sys; d=json.load(sys.stdin); assert (d['first_frame'], d['frames'])==(\$a-5, \$b-\$a+11), d\""
fails_with "trim says what to keep" "say what to keep" "$gapless" trim "$s/cat.c3d" "$work/x.c3d"
fails_with "trim: --range and --sign together are refused" "excludes" "$gapless" trim --sign --range 1:10 "$s/cat.c3d" "$work/x.c3d"
check "trim writes nothing when it refuses" bash -c "[ ! -e '$work/x.c3d' ]"

# --- several signs per take: segment --all, split ---------------------------------------
# Two isolated takes joined whole (rest, sign, rest, rest, sign, rest): each sign where segment
# finds it in its own take; a natural sentence: every cut within 3 frames of the truth.
check "segment --all finds both signs of two takes joined whole, each where segment finds it alone" bash -c \
  "'$gapless' splice --no-trim --no-align --frames 0 '$s/cat.c3d' '$s/black.c3d' -o '$work/joined.c3d' >/dev/null &&
   n=\$('$gapless' info --json '$s/cat.c3d' | $py -c 'import json,sys; print(json.load(sys.stdin)[\"frames\"])') &&
   '$gapless' segment --json '$s/cat.c3d' > '$work/a.json' && '$gapless' segment --json '$s/black.c3d' > '$work/b.json' &&
   '$gapless' segment --all --json '$work/joined.c3d' | $py -c \"import json,sys
d=json.load(sys.stdin)['signs']; a=json.load(open('$work/a.json')); b=json.load(open('$work/b.json'))
want=[(a['first_frame'], a['last_frame']), (b['first_frame']+\$n, b['last_frame']+\$n)]
got=[(x['first_frame'], x['last_frame']) for x in d]
assert len(got)==2 and all(abs(g[0]-w[0])<=3 and abs(g[1]-w[1])<=3 for g, w in zip(got, want)), (got, want)
assert all(x['confidence']==1 for x in d), d\""
check "segment --all cuts a natural sentence (table-wooden) at its transition, within 3 frames of the truth" bash -c \
  "'$gapless' segment --all --json '$s/table-wooden.truth.c3d' | $py -c \"import json,sys
d=json.load(sys.stdin)['signs']; t=[p for p in json.load(open('$s/table-wooden.truth.json'))['parts'] if p['what']!='transition']
assert len(d)==2, d
assert abs(d[0]['last_frame']-t[0]['last_frame'])<=3 and abs(d[1]['first_frame']-t[1]['first_frame'])<=3, (d, t)
assert 0 < d[0]['confidence'] < 1, d\""
check "segment --all --events writes a copy with Sign start / Sign end events, read back independently" bash -c \
  "'$gapless' segment --all '$work/joined.c3d' --events '$work/joined.signs.c3d' | grep -q '^wrote .*joined.signs.c3d: a copy of the take with 4 sign events' &&
   $py '$events_py' '$work/joined.signs.c3d' | $py -c \"import json,sys
e=[x for x in json.load(sys.stdin)['events'] if x['label'].startswith('Sign ')]
d=json.load(open('$work/a.json'))
assert [x['label'] for x in e]==['Sign start','Sign end']*2, e
assert abs(e[0]['frame']-d['first_frame'])<=3, (e, d)\" &&
   '$gapless' info '$work/joined.signs.c3d' | grep -q 'Sign start  — sign 1 of 2 (gapless segment, confidence 1)'"
check "split writes one take per sign, each the sign and its context, frame numbers kept" bash -c \
  "'$gapless' split '$work/joined.c3d' -o '$work/signs' --context 10 > '$work/split.txt' &&
   [ \$(ls '$work/signs' | wc -l) -eq 2 ] && [ -f '$work/signs/joined.01.c3d' ] && [ -f '$work/signs/joined.02.c3d' ] &&
   read -r a b < <('$gapless' segment --all --json '$work/joined.c3d' | $py -c 'import json,sys; x=json.load(sys.stdin)[\"signs\"][1]; print(x[\"first_frame\"], x[\"last_frame\"])') &&
   '$gapless' info --json '$work/signs/joined.02.c3d' | $py -c \"import json,sys; d=json.load(sys.stdin); assert (d['first_frame'], d['frames'])==(\$a-10, \$b-\$a+21), d\""
# Known glosses: the isolated takes as templates. cat-black is the pair the speed rule cannot
# split (the left hand joins cat and leaves black at its own pace).
check "segment --signs finds each gloss of cat-black by its isolated take, within 3 frames of the truth" bash -c \
  "'$gapless' segment --json '$s/cat-black.c3d' --signs '$s/cat.c3d,$s/black.c3d' | $py -c \"import json,sys
d=json.load(sys.stdin); g=d['signs']; t=[p for p in json.load(open('$s/cat-black.truth.json'))['parts'] if p['what']!='transition']
assert d['command']=='segment --all' and [x['name'] for x in g]==['cat', 'black'], g
assert all(abs(x['first_frame']-p['first_frame'])<=3 and abs(x['last_frame']-p['last_frame'])<=3 for x, p in zip(g, t)), (g, t)
assert all(0.5 < x['confidence'] <= 1 for x in g), g
assert any(n.startswith('template 1, cat: ') for n in d['notes']), d['notes']\""
check "segment --signs prints the glosses; --events names them; split --signs writes IN.01.GLOSS.c3d" bash -c \
  "'$gapless' segment '$s/cat-black.c3d' --signs '$s/cat.c3d,$s/black.c3d' --events '$work/cb.signs.c3d' > '$work/cb.txt' &&
   grep -Eq '^ +1  cat  frames 14[0-9] to ' '$work/cb.txt' && grep -Eq '^ +2  black  frames ' '$work/cb.txt' &&
   '$gapless' info '$work/cb.signs.c3d' | grep -q 'Sign start  — black: sign 2 of 2 (gapless segment, confidence 0' &&
   '$gapless' split '$s/cat-black.c3d' -o '$work/cb' --signs '$s/cat.c3d,$s/black.c3d' >/dev/null &&
   [ -f '$work/cb/cat-black.01.cat.c3d' ] && [ -f '$work/cb/cat-black.02.black.c3d' ]"
check "a template's range (FILE@FIRST:LAST) is its sign as given" bash -c \
  "'$gapless' segment --json '$s/cat-black.c3d' --signs '$s/cat.c3d@150:250,$s/black.c3d' | $py -c \"import json,sys
d=json.load(sys.stdin); assert any('cat.c3d frames 150 to 250 (as given)' in n for n in d['notes']), d['notes']\""
fails_with "segment --signs with a missing take names it" 'cannot read ".*absent.c3d": no such file' \
  "$gapless" segment "$s/cat-black.c3d" --signs "$s/cat.c3d,$s/absent.c3d"
fails_with "segment --signs with --range is refused" "--range gives one sign by hand" \
  "$gapless" segment "$s/cat-black.c3d" --signs "$s/cat.c3d" --range 1:100
fails_with "segment --all with the space rule is refused" "--all cuts every sign with the speed rule" \
  "$gapless" segment --all --rule space "$s/cat.c3d"
fails_with "--min-confidence without --all is refused" "--min-confidence goes with --all" \
  "$gapless" segment --min-confidence 0.5 "$s/cat.c3d"
if [ -d "$data" ]; then
  check "segment --all on the real sign-language take finds its one sign, where segment does" bash -c \
    "'$gapless' segment --json '$data/M1_02_v2_gest1_sample0.c3d' > '$work/m1.json' &&
     '$gapless' segment --all --json '$data/M1_02_v2_gest1_sample0.c3d' | $py -c \"import json,sys
d=json.load(sys.stdin)['signs']; m=json.load(open('$work/m1.json'))
assert [(x['first_frame'], x['last_frame']) for x in d]==[(m['first_frame'], m['last_frame'])], (d, m)\""
  check "segment --signs on the real take with its own sign as the template finds exactly that sign" bash -c \
    "'$gapless' segment --json '$data/M1_02_v2_gest1_sample0.c3d' --signs '$data/M1_02_v2_gest1_sample0.c3d@1098:1259' | $py -c \"import json,sys
d=json.load(sys.stdin)['signs']; assert [(x['name'], x['first_frame'], x['last_frame']) for x in d]==[('M1_02_v2_gest1_sample0', 1098, 1259)], d\""
fi

# --- resample --------------------------------------------------------------------------
# A reader of the points (Intel float files, as gapless writes them), for the checks below.
cat > "$work/points.py" <<'PY'
import struct, sys
def points(path):
    b = open(path, "rb").read()
    n, analog = struct.unpack_from("<HH", b, 2)
    first, last = struct.unpack_from("<HH", b, 6)
    start = struct.unpack_from("<H", b, 16)[0]
    frames, words = last - first + 1, 4 * n + analog
    data = struct.unpack_from("<%df" % (frames * words), b, (start - 1) * 512)
    return first, [[data[f * words + 4 * m:f * words + 4 * m + 4] for m in range(n)] for f in range(frames)]
PY
check "resample 100 -> 200 Hz keeps every old sample at its time, and 200 -> 100 Hz gives the take back" bash -c \
  "'$gapless' resample '$s/cat.truth.c3d' '$work/up.c3d' --rate 200 | grep -q '^wrote .*: [0-9]* frames at 200 Hz' &&
   '$gapless' resample '$work/up.c3d' '$work/down.c3d' --rate 100 | grep -q '^anti-aliasing: zero-phase Butterworth low-pass, order 4, 40 Hz' &&
   PYTHONPATH='$work' $py -c 'from points import points
f0, a = points(\"$s/cat.truth.c3d\"); f1, b = points(\"$work/up.c3d\"); f2, c = points(\"$work/down.c3d\")
assert (f0, f1, f2) == (1, 1, 1) and len(b) == 2 * len(a) - 1 and len(c) == len(a), (len(a), len(b), len(c))
err = max(abs(a[f][m][k] - b[2 * f][m][k]) for f in range(len(a)) for m in range(len(a[0])) for k in range(3))
assert err < 1e-3, err
back = max(abs(a[f][m][k] - c[f][m][k]) for f in range(len(a)) for m in range(len(a[0])) for k in range(3))
assert back < 0.05, back
print(err, back)'"
check "resample bridges a gap only where fill would fill it; a longer one stays a gap" bash -c \
  "'$gapless' info --json '$s/cat-black.c3d' > '$work/r0.json' &&
   '$gapless' resample '$s/cat-black.c3d' '$work/r1.c3d' --rate 200 --max-gap 0 | grep -q '^gaps: 0 of .* bridged' &&
   '$gapless' resample '$s/cat-black.c3d' '$work/r2.c3d' --rate 200 > '$work/r2.txt' &&
   '$gapless' fill --method spline --dry-run '$s/cat-black.c3d' > '$work/fill.txt' &&
   $py -c 'import json, re
before=json.load(open(\"$work/r0.json\"))[\"total_gaps\"]
left=int(re.search(r\"^after: +([0-9]+) gaps\", open(\"$work/fill.txt\").read(), re.M).group(1))
line=open(\"$work/r2.txt\").read()
assert re.search(r\"^gaps: %d of %d bridged by the spline .* %d kept as gaps$\" % (before-left, before, left), line, re.M), (line, before, left)' &&
   '$gapless' info --json '$work/r1.c3d' | $py -c 'import json,sys
d=json.load(sys.stdin); r=json.load(open(\"$work/r0.json\"))
assert abs(d[\"missing_fraction\"] - r[\"missing_fraction\"]) < 0.01, (d[\"missing_fraction\"], r[\"missing_fraction\"])'"
fails_with "resample refuses --cutoff going up" "--cutoff is the anti-aliasing low-pass of going down" \
  "$gapless" resample "$s/cat.c3d" "$work/x.c3d" --rate 200 --cutoff 30
fails_with "resample refuses a cutoff above the new Nyquist" "is not below the new Nyquist frequency 25 Hz" \
  "$gapless" resample "$s/cat.c3d" "$work/x.c3d" --rate 50 --cutoff 30
fails_with "resample needs --rate" "--rate is required" "$gapless" resample "$s/cat.c3d" "$work/x.c3d"
if [ -d "$data" ]; then
  check "resample of a real recording keeps its analog data when its rate is a multiple of the new rate" bash -c \
    "'$gapless' resample '$data/Eb015pi.c3d' '$work/eb100.c3d' --rate 100 >/dev/null &&
     '$gapless' info --json '$work/eb100.c3d' | $py -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"rate_hz\"], d[\"frames\"], d[\"analog_channels\"], d[\"analog_rate_hz\"])==(100, 899, 16, 200), d' &&
     '$gapless' resample '$data/Eb015pi.c3d' '$work/eb30.c3d' --rate 30 | grep -q '^analog: not written (16 channels at 200 Hz)'"
fi

# --- edit ------------------------------------------------------------------------------
check "edit --merge fills A's gaps from B (drops B), --drop and --rename, and says so" bash -c \
  "'$gapless' info --gaps --json '$s/cat-black.c3d' > '$work/cb.gaps.json' &&
   read -r a b both < <($py -c 'import json
g=json.load(open(\"$work/cb.gaps.json\"))[\"gaps\"]
f=lambda m: {r for x in g if x[\"marker\"]==m for r in range(x[\"first_frame\"], x[\"last_frame\"]+1)}
a, b = f(\"RTHM2\"), f(\"RTHM1\"); print(len(a), len(b), len(a & b))') && [ \$a -gt 0 ] &&
   '$gapless' edit '$s/cat-black.c3d' '$work/e.c3d' --merge RTHM2+RTHM1=RTHUMB --drop BHD --rename JAW=CHIN > '$work/e.txt' &&
   grep -q \"^merged RTHM1 into RTHM2: \$((a - both)) frames filled from it\" '$work/e.txt' &&
   grep -q '^dropped 2 points: BHD, RTHM1$' '$work/e.txt' && grep -q '^renamed JAW to CHIN$' '$work/e.txt' &&
   '$gapless' info --json '$work/e.c3d' | $py -c \"import json,sys
d=json.load(sys.stdin); m={x['name']: x for x in d['gap_report']}
assert d['points']==39 and 'BHD' not in m and 'RTHM1' not in m and 'JAW' not in m, sorted(m)
assert m['RTHUMB']['missing_frames']==\$both and m['CHIN']['missing_frames']==0, (m['RTHUMB'], m['CHIN'])\""
check "edit --keep keeps only the points named" bash -c \
  "'$gapless' edit '$s/cat-black.c3d' '$work/k.c3d' --keep RHAND,LHAND >/dev/null &&
   '$gapless' info --json '$work/k.c3d' | $py -c 'import json,sys; d=json.load(sys.stdin); assert [m[\"name\"] for m in d[\"gap_report\"]]==[\"RHAND\", \"LHAND\"], d'"
fails_with "edit refuses a rename onto a name that stays" "two points would be named LFHD" \
  "$gapless" edit "$s/cat-black.c3d" "$work/x.c3d" --rename JAW=LFHD
fails_with "edit refuses a merge that is not A+B" 'is not A+B or A+B=NEW' "$gapless" edit "$s/cat-black.c3d" "$work/x.c3d" --merge JAW
fails_with "edit names the nearest markers of an unknown one" "no marker NOPE in .*nearest: " \
  "$gapless" edit "$s/cat-black.c3d" "$work/x.c3d" --drop NOPE
fails_with "edit says what to edit" "say what to edit" "$gapless" edit "$s/cat-black.c3d" "$work/x.c3d"
check "edit writes nothing when it refuses" bash -c "[ ! -e '$work/x.c3d' ]"

# --- info --gaps, fill --dry-run ---------------------------------------------------------
check "info --gaps lists every gap with its frames; their sum is the missing total" bash -c \
  "'$gapless' info --json --gaps '$s/cat-black.c3d' | $py -c 'import json,sys
d=json.load(sys.stdin); g=d[\"gaps\"]
assert g and sum(x[\"frames\"] for x in g)==d[\"total_missing_frames\"], d[\"total_missing_frames\"]
assert all(x[\"last_frame\"]-x[\"first_frame\"]+1==x[\"frames\"] for x in g)
inner=[x for x in g if x[\"kind\"]==\"interior\"]
assert d[\"longest_interior_gap\"][\"frames\"]==max(x[\"frames\"] for x in inner), d[\"longest_interior_gap\"]' &&
   '$gapless' info --gaps '$s/cat-black.c3d' | grep -q '^longest interior gap: .*, frames [0-9]* to [0-9]* ([0-9]* frames)$' &&
   '$gapless' info --gaps '$s/cat-black.c3d' | grep -q '^every gap'"
check "fill --dry-run says what it would fill and writes nothing" bash -c \
  "'$gapless' fill --method pchip --dry-run --list '$s/cat-black.c3d' '$work/dry.c3d' | grep -q '^dry run: nothing written' &&
   [ ! -e '$work/dry.c3d' ] && '$gapless' fill --method pchip --dry-run '$s/cat-black.c3d' | grep -q '^after: '"
fails_with "fill without OUT and without --dry-run is refused" "OUT is required" "$gapless" fill --method pchip "$s/cat.c3d"

# --- events ------------------------------------------------------------------------------
check "splice writes its signs and transitions as C3D events an independent reader reads back" bash -c \
  "'$gapless' splice --method linear '$s/cat.c3d' '$s/black.c3d' '$s/pretty.c3d' -o '$work/cbp.c3d' --annotations '$work/cbp.json' >/dev/null &&
   $py '$events_py' '$work/cbp.c3d' > '$work/cbp.events.json' &&
   $py -c 'import json
e=json.load(open(\"$work/cbp.events.json\"))[\"events\"]; a=json.load(open(\"$work/cbp.json\"))
labels=[x[\"label\"] for x in e]
assert labels==[\"cat\",\"Transition start\",\"Transition end\",\"black\",\"Transition start\",\"Transition end\",\"pretty\"], labels
parts=[p for p in a[\"parts\"] if p[\"frames\"]>0]
want=[]
for p in parts:
  want += [p[\"first_frame\"]] if p[\"kind\"]==\"sign\" else [p[\"first_frame\"], p[\"last_frame\"]]
assert [x[\"frame\"] for x in e]==want, ([x[\"frame\"] for x in e], want)
assert all(x[\"context\"]==\"General\" for x in e) and \"cat to black\" in e[1][\"description\"], e'"
check "info shows the events, as the independent reader reads them" bash -c \
  "'$gapless' info --json '$work/cbp.c3d' | $py -c 'import json,sys
d=json.load(sys.stdin); ind=json.load(open(\"$work/cbp.events.json\"))[\"events\"]
assert [(x[\"frame\"], x[\"label\"], x[\"context\"], x[\"description\"]) for x in d[\"events\"]]==[(x[\"frame\"], x[\"label\"], x[\"context\"], x[\"description\"]) for x in ind], d[\"events\"]' &&
   '$gapless' info '$work/cbp.c3d' | grep -q '^events:   7$'"
check "splice keeps a take's own events at their new frames and says which it leaves out" bash -c \
  "'$gapless' splice --method linear '$work/cbp.c3d' '$s/cat.c3d' --range 60: --range 100:250 --hands RHAND,LHAND -o '$work/again.c3d' > '$work/again.txt' &&
   grep -q 'cbp.c3d: 6 of its 7 events kept at their new frames; left out, their frames are not in the sentence: cat at frame 1' '$work/again.txt' &&
   $py '$events_py' '$work/again.c3d' | $py -c 'import json,sys
e=json.load(sys.stdin)[\"events\"]; b=[x for x in e if x[\"label\"]==\"black\"]
assert len(b)==1 and b[0][\"frame\"]==json.load(open(\"$work/cbp.events.json\"))[\"events\"][3][\"frame\"]-59, (b, e)'"
check "trim keeps the events inside its frames (EVENT group times unchanged: frame 1 is 0 s)" bash -c \
  "read -r f < <($py -c 'import json; print(json.load(open(\"$work/cbp.events.json\"))[\"events\"][3][\"frame\"])') &&
   '$gapless' trim '$work/cbp.c3d@'\$f:\$((f + 10)) '$work/cut.c3d' | grep -q '^events: 1 kept, 6 outside' &&
   $py '$events_py' '$work/cut.c3d' | $py -c \"import json,sys; e=json.load(sys.stdin)['events']; assert [(x['label'], x['frame']) for x in e]==[('black', \$f)], e\""

if [ -d "$data" ]; then
  check "trim of a real recording keeps its analog samples and header events with their frames" bash -c \
    "'$gapless' trim '$data/Eb015pi.c3d@100:300' '$work/eb.c3d' > '$work/eb.txt' &&
     grep -q '^analog: 16 channels, 804 samples kept' '$work/eb.txt' && grep -q '^events: 2 kept, 1 outside' '$work/eb.txt' &&
     '$gapless' info --json '$work/eb.c3d' | $py -c 'import json,sys
d=json.load(sys.stdin); assert [(x[\"frame\"], x[\"label\"]) for x in d[\"events\"]]==[(137, \"RIC\"), (271, \"RHS\")], d[\"events\"]
assert d[\"analog_channels\"]==16 and d[\"first_frame\"]==100 and d[\"frames\"]==201, d'"
  check "info lists Plug-in-Gait's 12 events (TIMES stored flat) at the frames the independent reader finds" bash -c \
    "'$gapless' info --json '$data/PiG_Motion-FlatFoot-Full.c3d' > '$work/pig.json' &&
     $py '$events_py' '$data/PiG_Motion-FlatFoot-Full.c3d' > '$work/pig.events.json' &&
     $py -c 'import json
d=json.load(open(\"$work/pig.json\"))[\"events\"]; i=json.load(open(\"$work/pig.events.json\"))[\"events\"]
assert len(d)==12 and sorted((x[\"frame\"], x[\"context\"], x[\"label\"]) for x in d)==sorted((x[\"frame\"], x[\"context\"], x[\"label\"]) for x in i), (d, i)
assert [x[\"frame\"] for x in d]==sorted(x[\"frame\"] for x in d) and min(x[\"frame\"] for x in d)==154, d'"
  check "splice says it does not write analog data or force plates, and why" bash -c \
    "'$gapless' splice --no-trim --no-align --hands RFT1 --frames 10 '$data/Eb015pi.c3d@1:100' '$data/Eb015pi.c3d@200:300' -o '$work/ebs.c3d' 2>/dev/null |
     grep -q '^not written: the analog data of .*Eb015pi.c3d@1:100 (16 channels)'"
fi

check "plot marks the take's C3D events on every panel, labelled over the first of each marker" bash -c \
  "'$gapless' plot '$work/cbp.c3d' --markers RHAND,LHAND -o '$work/ev.svg' >/dev/null &&
   [ \$(grep -o 'class=\"event\"' '$work/ev.svg' | wc -l) -eq \$((7 * 2 * 3)) ] &&
   [ \$(grep -o 'class=\"event-label\"' '$work/ev.svg' | wc -l) -eq \$((7 * 2)) ] && grep -q '>General Transition start<' '$work/ev.svg' &&
   '$gapless' plot '$work/cbp.c3d@1:100' --markers RHAND -o '$work/ev1.svg' 2>/dev/null >/dev/null &&
   [ \$(grep -o 'class=\"event-label\"' '$work/ev1.svg' | wc -l) -eq 1 ]"

# --- reports -----------------------------------------------------------------------------
check "every report has the schema, its version and the command; --report writes it beside the text" bash -c \
  "'$gapless' info --json '$s/cat.c3d' | $py -c 'import json,sys; d=json.load(sys.stdin); assert (d[\"schema\"], d[\"schema_version\"], d[\"command\"])==(\"gapless-report\", 1, \"info\"), d' &&
   '$gapless' info '$s/cat.c3d' --report '$work/info.json' | grep -q '^markers:  41' &&
   '$gapless' segment '$s/cat.c3d' --report '$work/seg.json' | grep -q '^sign: ' &&
   '$gapless' segment --all --json '$s/cat.c3d' | $py -c 'import json,sys; d=json.load(sys.stdin); assert d[\"command\"]==\"segment --all\" and len(d[\"signs\"])==1, d' &&
   '$gapless' compare '$work/cbp.c3d' '$s/cat-black.c3d' --report '$work/cmp.json' | grep -q '^compared ' &&
   $py -c 'import json
for f, c in ((\"info\", \"info\"), (\"seg\", \"segment\"), (\"cmp\", \"compare\")):
  d=json.load(open(\"$work/%s.json\" % f)); assert (d[\"schema\"], d[\"schema_version\"], d[\"command\"])==(\"gapless-report\", 1, c), d
assert json.load(open(\"$work/seg.json\"))[\"first_frame\"] > 1'"
check "splice --json: the report alone on stdout (the log on stderr), with its parts and events" bash -c \
  "'$gapless' splice --method linear --json '$s/cat.c3d' '$s/black.c3d' -o '$work/sj.c3d' 2>'$work/sj.log' | $py -c 'import json,sys
d=json.load(sys.stdin); assert d[\"command\"]==\"splice\" and d[\"output\"].endswith(\"sj.c3d\"), d
assert [p[\"kind\"] for p in d[\"parts\"]]==[\"sign\", \"transition\", \"sign\"] and [e[\"label\"] for e in d[\"events\"]]==[\"cat\", \"Transition start\", \"Transition end\", \"black\"], d
assert d[\"frames\"]==d[\"parts\"][-1][\"last_frame\"] and \"sources\" not in d' && grep -q '^wrote .*sj.c3d' '$work/sj.log'"
fails_with "a report is never written over an input" "refusing to overwrite the input file" \
  "$gapless" info "$s/cat.c3d" --report "$s/cat.c3d"

check "resample keeps the EVENT group's times and moves nothing else" bash -c \
  "'$gapless' resample '$work/cbp.c3d' '$work/cbp200.c3d' --rate 200 >/dev/null &&
   $py '$events_py' '$work/cbp200.c3d' | $py -c 'import json,sys
a=json.load(open(\"$work/cbp.events.json\"))[\"events\"]; b=json.load(sys.stdin)[\"events\"]
assert [(x[\"label\"], round(x[\"time_s\"], 4)) for x in a]==[(x[\"label\"], round(x[\"time_s\"], 4)) for x in b], (a, b)
assert [2 * x[\"frame\"] - 1 for x in a]==[x[\"frame\"] for x in b], (a, b)'"

check "compare cuts a natural take that has Sign start / Sign end events at them (segment --events writes them)" bash -c \
  "'$gapless' segment --range 150:330 '$s/cat-black.c3d' --events '$work/cb.events.c3d' > /dev/null &&
   '$gapless' compare '$work/cbp.c3d' '$work/cb.events.c3d' | head -1 |
     grep -q 'with .*cb.events.c3d frames 150 to 330: its signing, from its first Sign start event to its last Sign end' &&
   '$gapless' compare '$work/cbp.c3d' '$work/cb.events.c3d@160:300' | head -1 | grep -q 'frames 160 to 300: the range given'"

# --- one take's JSON report: fill, filter, clean ----------------------------------------
cat > "$work/take_report.py" <<'PY'
import json, sys
# take_report.py REPORT.json COMMAND INFO_OF_INPUT.json INFO_OF_OUTPUT.json|- STAGE,STAGE,...
d = json.load(open(sys.argv[1]))
assert (d["schema"], d["schema_version"], d["command"]) == ("gapless-report", 1, sys.argv[2]), d
before = json.load(open(sys.argv[3]))
assert (d["gaps_before"], d["missing_before"]) == (before["total_gaps"], before["total_missing_frames"]), d
if sys.argv[4] != "-":
    after = json.load(open(sys.argv[4]))
    assert (d["gaps_after"], d["missing_after"]) == (after["total_gaps"], after["total_missing_frames"]), d
assert [s["stage"] for s in d["stages"]] == sys.argv[5].split(","), [s["stage"] for s in d["stages"]]
for s in d["stages"]:
    if "gaps" in s:  # a fill: every gap of the take's markers, filled or left, with its frames
        assert len(s["gaps"]) == s["filled_gaps"] + s["left_gaps"], s
        assert sum(g["frames"] for g in s["gaps"] if g["outcome"] == "filled") == s["filled_frames"], s
        for g in s["gaps"]:
            assert g["last_frame"] - g["first_frame"] + 1 == g["frames"] and g["marker"] in g["description"], g
    if "replaced" in s:
        assert all(r["axis"] in "xyz" for r in s["replaced"]), s
PY
"$gapless" info --json "$s/cat.c3d" > "$work/cat.info.json"
check "fill --json: the report alone on stdout, gap by gap, agreeing with info before and after" bash -c \
  "'$gapless' fill '$s/cat.c3d' '$work/cat.filled.c3d' --json > '$work/fill.json' 2> '$work/fill.log' &&
   grep -q '^wrote ' '$work/fill.log' && '$gapless' info --json '$work/cat.filled.c3d' > '$work/filled.info.json' &&
   $py '$work/take_report.py' '$work/fill.json' fill '$work/cat.info.json' '$work/filled.info.json' fill &&
   $py -c 'import json; d=json.load(open(\"$work/fill.json\")); g=d[\"stages\"][0][\"gaps\"]; assert len(g)==json.load(open(\"$work/cat.info.json\"))[\"total_gaps\"], len(g)'"
check "fill --dry-run --report FILE: the text as before, the report beside it, no output written" bash -c \
  "'$gapless' fill '$s/cat.c3d' --dry-run --report '$work/dry.json' > '$work/dry.txt' && grep -q '^dry run: nothing written' '$work/dry.txt' &&
   $py '$work/take_report.py' '$work/dry.json' 'fill --dry-run' '$work/cat.info.json' - fill &&
   $py -c 'import json; assert json.load(open(\"$work/dry.json\"))[\"output\"] is None'"
check "filter --json: each filter's report and the per-marker table" bash -c \
  "'$gapless' filter '$s/cat.c3d' '$work/cat.filtered.c3d' --hampel 5,3 --lowpass 6 --json > '$work/filter.json' 2>/dev/null &&
   $py '$work/take_report.py' '$work/filter.json' filter '$work/cat.info.json' - hampel,lowpass &&
   $py -c 'import json; d=json.load(open(\"$work/filter.json\")); assert len(d[\"markers\"])==json.load(open(\"$work/cat.info.json\"))[\"points\"] and d[\"spikes\"]==sum(m[\"spikes\"] for m in d[\"markers\"])==len(d[\"stages\"][0][\"replaced\"]), d[\"spikes\"]'"
check "clean --report FILE: every stage's library report, in the order the stages ran" bash -c \
  "'$gapless' clean '$s/cat-black.c3d' '$work/cb.clean.c3d' --report '$work/clean.json' > '$work/clean.txt' &&
   grep -q '^\[relabel\] ' '$work/clean.txt' && '$gapless' info --json '$s/cat-black.c3d' > '$work/cb.info.json' &&
   '$gapless' info --json '$work/cb.clean.c3d' > '$work/cb.clean.info.json' &&
   $py '$work/take_report.py' '$work/clean.json' clean '$work/cb.info.json' '$work/cb.clean.info.json' relabel,fill,despike,lowpass"
mkdir -p "$work/few" && cp "$s/cat.c3d" "$work/few/"
fails_with "--json with a folder is refused: a batch's report is --report" "for the folder .* give --report FILE.json" \
  "$gapless" fill "$work/few" -o "$work/few.out" --json

finish
