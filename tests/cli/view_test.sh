#!/usr/bin/env bash
# Tests of `gapless view`: the command line, then the page itself driven in headless Chromium
# from a wrapper page that loads it in an iframe and reports into its own DOM.
# Usage: view_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
# Without Chromium the browser checks cannot run: exit 77 (ctest: skipped), or a failure when
# GAPLESS_REQUIRE_BROWSER=1. CHROMIUM=/path/to/chromium picks the browser.
source "$(dirname "$0")/harness.sh" "$@"

"$demo_clip" "$work/raw.c3d" >/dev/null && "$demo_clip" "$work/second.c3d" --seed 2 >/dev/null ||
  { echo "demo clip failed"; echo "0 passed, 1 failed"; exit 1; }
cp "$work/raw.c3d" "$work/raw.copy"
"$gapless" splice --no-trim --no-align --frames 25 --method linear "$work/raw.c3d" "$work/second.c3d" \
  -o "$work/spliced.c3d" --annotations "$work/spliced.json" >/dev/null || { echo "splice failed"; exit 1; }
# The demo clip at 120 Hz: POINT:RATE (and the header's rate) patched.
python3 - "$work/raw.c3d" "$work/fast.c3d" <<'PY' || { echo "rate patch failed"; exit 1; }
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
struct.pack_into("<f", b, 20, 120.0)
at = 0
while (at := b.find(b"RATE", at + 1)) > 0:
    if b[at - 2] == 4 and b[at + 6] == 4 and b[at + 7] == 0 and struct.unpack_from("<f", b, at + 8)[0] == 100.0:
        struct.pack_into("<f", b, at + 8, 120.0)
open(sys.argv[2], "wb").write(b)
PY

# Reads a page's data block back: python3 "$work/page.py" COMMAND PAGE ARGS... exits non-zero with the reason.
cat >"$work/page.py" <<'PY'
import json, math, re, sys

def take(page, n=0):
    text = open(page).read()
    return json.loads(re.search(r'id="gapless-data">(.*?)</script>', text, re.S).group(1))["takes"][n]

def events(page, info):
    """The take's events are the file's (gapless info), at the same frames, in order."""
    got = [(e["frame"], e["label"], e["context"], e["source"]) for e in take(page)["events"]]
    want = [(e["frame"], e["label"], e["context"], e["source"]) for e in json.load(open(info))["events"]]
    assert got == want and got, (got, want)
    if "sentence" in page:
        assert {"cat", "Transition start", "Transition end"} <= {e[1] for e in got}, got

def variation(t, a, b):
    """Standard deviation over mean of the distance of markers a and b over the frames both are seen."""
    n, p, d = len(t["names"]), t["positions"], []
    for f in range(t["frames"]):
        x, y = p[3 * (f * n + a):3 * (f * n + a) + 3], p[3 * (f * n + b):3 * (f * n + b) + 3]
        if None not in x and None not in y: d.append(math.dist(x, y))
    mean = sum(d) / len(d)
    return math.sqrt(max(0, sum(v * v for v in d) / len(d) - mean * mean)) / mean

def rigid(page, tolerance, at_least):
    """Every link joins a rigid pair (its distance varies less than `tolerance` of its mean), and
    there are at least `at_least` of them."""
    t = take(page)
    assert len(t["links"]) >= int(at_least), f"{len(t['links'])} links"
    for a, b in t["links"]:
        v = variation(t, a, b)
        assert v <= float(tolerance), (t["names"][a], t["names"][b], v)

PIG = ["LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "RBAK", "LSHO", "LELB", "LWRA", "LWRB", "LFIN",
       "RSHO", "RELB", "RWRA", "RWRB", "RFIN", "LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB", "LANK",
       "LHEE", "LTOE", "RTHI", "RKNE", "RTIB", "RANK", "RHEE", "RTOE"]

def pig(page, info):
    """Every Plug-in-Gait marker is linked; T10 and STRN to the pelvis; the model outputs
    (gapless info's roles) and the axis points (PELO, PELA, PELL, PELP, ...) hidden, and no
    link touches a hidden point."""
    t = take(page)
    names, hidden = t["names"], set(t["hidden"])
    ends = {names[m] for l in t["links"] for m in l}
    assert set(PIG) <= ends, sorted(set(PIG) - ends)
    links = {tuple(sorted((names[a], names[b]))) for a, b in t["links"]}
    for pair in [("LPSI", "T10"), ("RPSI", "T10"), ("LASI", "STRN"), ("RASI", "STRN")]:
        assert pair in links, pair
    roles = {m["name"]: m["role"] for m in json.load(open(info))["gap_report"]}
    outputs = {i for i, n in enumerate(names) if roles[n] != "marker"}
    axis = {i for i, n in enumerate(names) if len(n) >= 3 and all(n[:-1] + s in names for s in "OALP") and n[-1] in "OALP"}
    assert hidden == outputs | axis and len(outputs) == 80 and len(axis) == 76, (len(hidden), len(outputs), len(axis))
    assert not any(a in hidden or b in hidden for a, b in t["links"])

globals()[sys.argv[1]](*sys.argv[2:])
PY

# --- the command line --------------------------------------------------------------------
check "view writes one page" bash -c "'$gapless' view '$work/raw.c3d' -o '$work/one.html' | grep -q '^wrote .*one.html'"
check "view writes a page of two takes with annotations and extra links" bash -c \
  "'$gapless' view '$work/spliced.c3d' '$work/raw.c3d' --labels spliced,natural --annotations '$work/spliced.json' \
     --links RFIN-CLAV --trail 0.5 --title 'spliced </script> vs natural' -o '$work/two.html' | grep -q '1 of them transitions'"
check "the page is one file with no external reference" bash -c \
  "! grep -Eiq 'https?://|<(script|img|link|iframe|audio|video|source|embed|object)[^>]*(src|href|data)=|@import|url\(' '$work/one.html' '$work/two.html'"
check "the page forbids every request (CSP default-src 'none')" \
  grep -q "http-equiv=\"Content-Security-Policy\" content=\"default-src 'none';" "$work/one.html"
check "the data block holds every sample to 0.1 mm, gaps as null" python3 - "$work/one.html" <<'PY'
import json, re, sys
page = open(sys.argv[1]).read()
d = json.loads(re.search(r'<script type="application/json" id="gapless-data">(.*?)</script>', page, re.S).group(1))
t = d["takes"][0]
assert (d["rate"], t["frames"], len(t["names"]), t["first_frame"]) == (100, 600, 12, 1), d
p = t["positions"]
assert len(p) == 600 * 12 * 3, len(p)
assert p.count(None) == 3 * 1128, p.count(None)  # gapless info: 1128 missing marker-frames
assert all(v is None or round(v, 1) == v for v in p)
names = t["names"]
links = {tuple(sorted((names[a], names[b]))) for a, b in t["links"]}
for pair in [("CLAV", "RSHO"), ("RELB", "RSHO"), ("RELB", "RWRA"), ("RHAND", "RWRA"), ("RHAND", "RIDX3")]:
    assert pair in links, (pair, links)
assert [names[m] for m in t["trail"]] == ["RHAND"], t["trail"]
assert d["vertical"] == 2 and d["parts"] == []
PY
check "the two-take page carries labels, transitions, links and the title safely" python3 - "$work/two.html" <<'PY'
import json, re, sys
page = open(sys.argv[1]).read()
assert page.count("</script>") == 2, "a title broke out of its script block"
assert "<title>spliced &lt;/script&gt; vs natural</title>" in page
d = json.loads(re.search(r'<script type="application/json" id="gapless-data">(.*?)</script>', page, re.S).group(1))
assert [t["label"] for t in d["takes"]] == ["spliced", "natural"]
assert [(p["kind"], p["first_frame"], p["last_frame"]) for p in d["parts"]] == \
    [("sign", 1, 600), ("transition", 601, 625), ("sign", 626, 1225)], d["parts"]
assert d["title"] == "spliced </script> vs natural" and d["trail_seconds"] == 0.5
for t in d["takes"]:
    assert sorted((t["names"].index("CLAV"), t["names"].index("RFIN"))) in t["links"], t["links"]
PY
check "every one of the synthetic signer's 41 markers is linked into the figure" bash -c \
  "'$gapless' synth '$work/synth' >/dev/null && '$gapless' view '$work/synth/cat.truth.c3d' -o '$work/synth.html' >/dev/null &&
   python3 - '$work/synth.html' <<'PY'
import json, re, sys
page = open(sys.argv[1]).read()
t = json.loads(re.search(r'id=\"gapless-data\">(.*?)</script>', page, re.S).group(1))['takes'][0]
names = t['names']
links = {tuple(sorted((names[a], names[b]))) for a, b in t['links']}
assert len(names) == 41 and {n for l in links for n in l} == set(names), sorted(set(names) - {n for l in links for n in l})
for pair in ['LFHD-RFHD', 'BHD-C7', 'C7-T10', 'CLAV-STRN', 'LELB-LSHO', 'LELB-LWRA', 'LHAND-LWRB', 'LIDX1-LIDX3',
             'LTHM1-LTHM2', 'LTHM2-LTHM3', 'RPNK1-RPNK3', 'RHAND-RIDX1']:
    assert tuple(pair.split('-')) in links, pair
PY"
check "--skeleton draws the calibrated thesis-41 skeleton's bones beside the signer's markers" bash -c \
  "'$gapless' view '$work/synth/cat.c3d' --skeleton thesis-41 -o '$work/bones.html' | grep -q 'skeleton thesis-41 (template thesis-41 calibrated to cat.c3d): 19 joints, 18 bones' &&
   python3 - '$work/bones.html' <<'PY'
import json, math, re, sys
page = open(sys.argv[1]).read()
t = json.loads(re.search(r'id=\"gapless-data\">(.*?)</script>', page, re.S).group(1))['takes'][0]
s = t['skeleton']
joints, frames = s['joints'], t['frames']
assert s['name'] == 'thesis-41' and len(joints) == 19 and len(s['bones']) == 18, (s['name'], len(joints))
assert len(s['positions']) == 3 * len(joints) * frames
# The hand joint (the wrist) lies between the two wrist markers wherever both are seen.
m, n, j = t['names'].index('RWRA'), t['names'].index('RWRB'), joints.index('RightHand')
checked = 0
for f in range(frames):
    a = t['positions'][3 * (f * len(t['names']) + m):][:3]
    b = t['positions'][3 * (f * len(t['names']) + n):][:3]
    w = s['positions'][3 * (f * len(joints) + j):][:3]
    if None in a or None in b or None in w: continue
    assert math.dist(w, [(x + y) / 2 for x, y in zip(a, b)]) < 5, (f, w, a, b)
    checked += 1
assert checked > frames / 2, checked
PY"
# A spliced synthetic sentence: gapless splice writes "cat", "Transition start" and "Transition end" events.
"$gapless" splice "$work/synth/cat.c3d" "$work/synth/black.c3d" -o "$work/sentence.c3d" --annotations "$work/sentence.json" >/dev/null &&
  "$gapless" info --json "$work/sentence.c3d" >"$work/sentence.info.json" ||
  { echo "splicing the synthetic sentence failed"; failed=$((failed + 1)); }
check "the page carries every event of the take (EVENT group and header) at its frame" bash -c \
  "'$gapless' view '$work/sentence.c3d' --annotations '$work/sentence.json' -o '$work/sentence.html' | grep -Eq ', [1-9][0-9]* events' &&
   python3 '$work/page.py' events '$work/sentence.html' '$work/sentence.info.json'"
# The signer's markers renamed M01 ... M41 (POINT:LABELS patched): a set no rule knows.
python3 - "$work/synth/cat.truth.c3d" "$work/anonymous.c3d" <<'PY' || { echo "renaming the markers failed"; failed=$((failed + 1)); }
import sys
b = bytearray(open(sys.argv[1], "rb").read())
at = b.find(b"LABELS")
while at > 0 and not (b[at - 2] == 6 and b[at + 8] == 0xFF and b[at + 9] == 2 and b[at + 11] == 41):
    at = b.find(b"LABELS", at + 1)
assert at > 0, "no POINT:LABELS of 41 names"
size = b[at + 10]
for i in range(41):
    b[at + 12 + i * size:at + 12 + (i + 1) * size] = ("M%02d" % (i + 1)).ljust(size).encode()
open(sys.argv[2], "wb").write(b)
PY
check "an unknown marker set is joined by its rigid pairs, and by nothing else" bash -c \
  "'$gapless' view '$work/anonymous.c3d' -o '$work/anonymous.html' | grep -Eq ' [1-9][0-9]* links \(([0-9]+) of them from rigid distances\)' &&
   python3 '$work/page.py' rigid '$work/anonymous.html' 0.06 25"
if [ -d "$data" ] && [ -f "$data/PiG_Motion-FlatFoot-Full.c3d" ] && [ -f "$data/golfswing.c3d" ]; then
  "$gapless" info --json "$data/PiG_Motion-FlatFoot-Full.c3d" >"$work/pig.info.json"
  check "Plug-in-Gait: every marker linked, the trunk to the pelvis, model outputs and axis points hidden" bash -c \
    "'$gapless' view '$data/PiG_Motion-FlatFoot-Full.c3d' -o '$work/pig.html' | grep -q 'hidden until asked for: 80 model outputs, 76 axis points' &&
     python3 '$work/page.py' pig '$work/pig.html' '$work/pig.info.json' &&
     python3 '$work/page.py' events '$work/pig.html' '$work/pig.info.json'"
  check "a real take of an unknown set (golfswing.c3d) is joined by its rigid pairs" bash -c \
    "'$gapless' view '$data/golfswing.c3d' -o '$work/unknown.html' >/dev/null && python3 '$work/page.py' rigid '$work/unknown.html' 0.06 10"
else
  echo "SKIPPED: the Plug-in-Gait and unknown-set checks (PiG_Motion-FlatFoot-Full.c3d or golfswing.c3d absent)"
fi
fails_with "--skeleton with a template the take does not fit names its missing markers" "the take has no marker" \
  "$gapless" view "$work/raw.c3d" --skeleton plug-in-gait -o "$work/x.html"
fails_with "two takes at different rates name both" "raw.c3d is at 100 Hz and .*fast.c3d at 120 Hz" \
  "$gapless" view "$work/raw.c3d" "$work/fast.c3d" -o "$work/x.html"
fails_with "an unknown link marker is named" 'no marker NOPE in' \
  "$gapless" view "$work/raw.c3d" --links RFIN-NOPE -o "$work/x.html"
fails_with "a link that is not A-B" 'is not A-B' "$gapless" view "$work/raw.c3d" --links RFIN -o "$work/x.html"
fails_with "labels must match the takes" '--labels names 1 takes but 2' \
  "$gapless" view "$work/raw.c3d" "$work/second.c3d" --labels one -o "$work/x.html"
fails_with "annotations outside the take" 'is outside' \
  "$gapless" view "$work/raw.c3d" --annotations "$work/spliced.json" -o "$work/x.html"
echo '{"parts": [' >"$work/broken.json"
fails_with "annotations that are not JSON" 'is not valid JSON' \
  "$gapless" view "$work/spliced.c3d" --annotations "$work/broken.json" -o "$work/x.html"
fails_with "three takes" 'not expected' "$gapless" view "$work/raw.c3d" "$work/raw.c3d" "$work/raw.c3d" -o "$work/x.html"
fails_with "view refuses to overwrite its input" "refusing to overwrite" "$gapless" view "$work/raw.c3d" -o "$work/raw.c3d"
fails_with "view refuses to overwrite its second input" "refusing to overwrite" \
  "$gapless" view "$work/second.c3d" "$work/raw.c3d" -o "$work/./raw.c3d"
check "the input is unchanged" cmp "$work/raw.c3d" "$work/raw.copy"
"$gapless" skeleton --template thesis-41 --write-template "$work/template.json" >/dev/null &&
  "$gapless" skeleton "$work/synth/cat.c3d" -o "$work/skeleton.json" >/dev/null &&
  cp "$work/template.json" "$work/template.copy" && cp "$work/skeleton.json" "$work/skeleton.copy" ||
  { echo "writing the template and skeleton files failed"; failed=$((failed + 1)); }
fails_with "view refuses to overwrite its --skeleton template file" "refusing to overwrite" \
  "$gapless" view "$work/synth/cat.c3d" --skeleton "$work/template.json" -o "$work/template.json"
fails_with "view refuses to overwrite its --skeleton skeleton file" "refusing to overwrite" \
  "$gapless" view "$work/synth/cat.c3d" --skeleton "$work/skeleton.json" -o "$work/./skeleton.json"
check "the --skeleton files are unchanged" bash -c "cmp '$work/template.json' '$work/template.copy' && cmp '$work/skeleton.json' '$work/skeleton.copy'"
if [ -d "$data" ] && [ -f "$data/test1.c3d" ]; then
  check "a y-up recording is shown y-up" bash -c "'$gapless' view '$data/test1.c3d' -o '$work/real.html' | grep -q 'vertical axis y'"
else
  echo "SKIPPED: the real-recording check ($data/test1.c3d is absent)"
fi

# --- the page in a browser ---------------------------------------------------------------
chromium=${CHROMIUM-$(command -v chromium || command -v chromium-browser || command -v google-chrome)}
skip_without "$chromium" chromium GAPLESS_REQUIRE_BROWSER "the browser checks of the page"

cat >"$work/wrapper.html" <<'HTML'
<!doctype html>
<html><body>
<pre id="results">running</pre>
<iframe id="one" src="one.html" width="800" height="500"></iframe>
<iframe id="two" src="two.html" width="1100" height="500"></iframe>
<iframe id="sentence" src="sentence.html" width="800" height="500"></iframe>
<iframe id="anonymous" src="anonymous.html" width="800" height="500"></iframe>
<iframe id="pig" src="pig.html" width="800" height="500"></iframe>
<iframe id="real" src="real.html" width="800" height="500"></iframe>
<script src="expected.js"></script>
<script>
"use strict";
const lines = [];
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
const check = (name, ok, detail) => lines.push((ok ? "PASS " : "FAIL ") + name + " (" + detail + ")");
const loaded = (frame) => new Promise((resolve) => {
  const ready = () => frame.contentWindow && frame.contentWindow.gaplessPlayer;
  if (ready()) resolve(); else frame.addEventListener("load", resolve, { once: true });
});
const image = (canvas) => canvas.getContext("2d").getImageData(0, 0, canvas.width, canvas.height).data;
// Pixels that differ from the background (the corner pixel), and pixels that differ between two images.
function ink(canvas) {
  const d = image(canvas);
  let n = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] !== d[0] || d[i + 1] !== d[1] || d[i + 2] !== d[2]) ++n;
  return n;
}
function changed(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) ++n;
  return n;
}
function input(element, value, events) {
  element.value = value;
  for (const type of events) element.dispatchEvent(new Event(type, { bubbles: true }));
}
async function played(doc, player, speed, ms) { // frames advanced in `ms` of (virtual) time at `speed`
  input(doc.getElementById("speed"), String(speed), ["change"]);
  input(doc.getElementById("scrub"), String(player.firstFrame), ["input", "change"]);
  const from = player.frame();
  doc.getElementById("play").click();
  await sleep(ms);
  doc.getElementById("play").click();
  return player.frame() - from;
}
async function run() {
  const one = document.getElementById("one"), two = document.getElementById("two");
  const others = ["sentence", "anonymous"].concat(expected.data ? ["pig", "real"] : []).map((id) => document.getElementById(id));
  await Promise.all([loaded(one), loaded(two), ...others.map(loaded)]);
  const doc = one.contentDocument, p = one.contentWindow.gaplessPlayer;
  check("the player starts", !!p && p.frames === 600 && p.firstFrame === 1 && p.rate === 100, p && p.frames);
  const canvas = doc.querySelector("canvas");

  // (a), (b): play draws and advances.
  const f0 = p.frame();
  doc.getElementById("play").click();
  await sleep(500);
  check("play plays", p.playing() && /pause/.test(doc.getElementById("play").textContent), doc.getElementById("play").textContent);
  const inked = ink(canvas);
  check("the canvas is not blank after play", inked > 600, inked + " pixels drawn");
  const f1 = p.frame();
  check("the frame advances while playing", f1 > f0 + 20, f0 + " -> " + f1);
  doc.getElementById("play").click();
  const f2 = p.frame();
  await sleep(300);
  check("pause stops", !p.playing() && p.frame() === f2, f2 + " -> " + p.frame());

  // (c): the scrubber moves the readout and redraws.
  const before = image(canvas);
  input(doc.getElementById("scrub"), "301", ["input", "change"]);
  const readout = doc.getElementById("frame").textContent;
  check("the scrubber sets the frame", p.frame() === 301 && /frame 301\b/.test(readout) && /3\.00 s/.test(readout), readout);
  const moved = changed(before, image(canvas));
  check("the scrubber redraws", moved > 50, moved + " pixels changed");
  const withTrails = image(canvas);
  doc.getElementById("trails").click();
  const trailPixels = changed(withTrails, image(canvas));
  doc.getElementById("trails").click();
  check("the trails checkbox draws and hides the hand's trail", trailPixels > 20, trailPixels + " pixels changed");
  const still = image(canvas);
  canvas.dispatchEvent(new PointerEvent("pointerdown", { clientX: 100, clientY: 100, pointerId: 1, bubbles: true }));
  canvas.dispatchEvent(new PointerEvent("pointermove", { clientX: 180, clientY: 120, pointerId: 1, bubbles: true }));
  canvas.dispatchEvent(new PointerEvent("pointerup", { clientX: 180, clientY: 120, pointerId: 1, bubbles: true }));
  const orbited = changed(still, image(canvas));
  check("dragging orbits the camera", orbited > 50 && p.frame() === 301, orbited + " pixels changed");

  // (d): 25 % advances a quarter of 100 % over the same time.
  const full = await played(doc, p, 1, 1000);
  const quarter = await played(doc, p, 0.25, 1000);
  check("100 % plays about the rate", full >= 80 && full <= 120, full + " frames in 1 s at 100 Hz");
  check("25 % plays a quarter as many frames", p.speed() === 0.25 && quarter >= 0.18 * full && quarter <= 0.32 * full,
        quarter + " vs " + full + " frames");
  const half = await played(doc, p, 0.5, 1000);
  check("50 % plays half as many frames", half >= 0.4 * full && half <= 0.6 * full, half + " vs " + full + " frames");

  // (e): two takes, two figures; the transition is marked and named.
  const doc2 = two.contentDocument, p2 = two.contentWindow.gaplessPlayer;
  const canvases = [...doc2.querySelectorAll("canvas")];
  input(doc2.getElementById("scrub"), "300", ["input", "change"]);
  const inks = canvases.map(ink);
  check("the two-take page draws two figures", canvases.length === 2 && inks.every((n) => n > 600), inks.join(", "));
  const labels = [...doc2.querySelectorAll("figcaption b")].map((b) => b.textContent).join(", ");
  check("the takes are labelled", labels === "spliced, natural", labels);
  check("the timeline shades the transition", doc2.querySelectorAll("#timeline div").length === 1,
        doc2.querySelectorAll("#timeline div").length + " shaded spans");
  input(doc2.getElementById("scrub"), "610", ["input", "change"]);
  const part = doc2.getElementById("part").textContent;
  check("the current part is named", /^transition/.test(part) && p2.part() === part, part);
  input(doc2.getElementById("scrub"), "1000", ["input", "change"]);
  const captions = [...doc2.querySelectorAll("figcaption span")].map((s) => s.textContent);
  check("the shorter take holds its last frame", /frame 1000\b/.test(captions[0]) && /frame 600 .*held/.test(captions[1]) &&
        doc2.getElementById("part").textContent === "sign 2", captions.join(" | "));

  // (g): the camera frames the subject, follows it, pans and zooms.
  const dataOf = (d) => JSON.parse(d.getElementById("gapless-data").textContent);
  // The box of a take's shown markers (not the hidden ones) over row r, or every row, in the recording's axes.
  function boxOf(t, r) {
    const n = t.names.length, hidden = new Set(t.hidden), lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let f = r === undefined ? 0 : r; f <= (r === undefined ? t.frames - 1 : r); ++f)
      for (let m = 0; m < n; ++m) {
        const i = 3 * (f * n + m);
        if (hidden.has(m) || t.positions[i] === null) continue;
        for (let a = 0; a < 3; ++a) { lo[a] = Math.min(lo[a], t.positions[i + a]); hi[a] = Math.max(hi[a], t.positions[i + a]); }
      }
    return { lo, hi };
  }
  const inside = (q, box) => [0, 1, 2].every((a) => q[a] >= box.lo[a] && q[a] <= box.hi[a]);
  const show = (q) => "(" + q.map((v) => v.toFixed(0)).join(", ") + ")";
  const showBox = (b) => show(b.lo) + " to " + show(b.hi);
  const key = (d, k, shift) => d.dispatchEvent(new d.defaultView.KeyboardEvent("keydown", { key: k, shiftKey: !!shift, bubbles: true }));
  const pointer = (c, type, x, y, extra) => c.dispatchEvent(new c.ownerDocument.defaultView.PointerEvent(type,
    Object.assign({ clientX: x, clientY: y, pointerId: 1, bubbles: true }, extra || {})));
  {
    p.pause(); p.reset(); p.setFrame(301);
    const take = dataOf(doc).takes[0], c = p.camera(0), box = boxOf(take);
    check("the camera turns about the subject's box", inside(c.target, box) && !c.follow && Math.hypot(...c.target) > 100,
          show(c.target) + " in " + showBox(box));
    const before = image(canvas), t0 = c.target;
    pointer(canvas, "pointerdown", 200, 200, { shiftKey: true });
    pointer(canvas, "pointermove", 260, 230, { shiftKey: true });
    pointer(canvas, "pointerup", 260, 230, { shiftKey: true });
    const t1 = p.camera(0).target, moved = Math.hypot(t1[0] - t0[0], t1[1] - t0[1], t1[2] - t0[2]);
    check("shift-drag pans (the target moves, the frame stays)", moved > 10 && changed(before, image(canvas)) > 50 && p.frame() === 301,
          show(t0) + " -> " + show(t1));
    pointer(canvas, "pointerdown", 200, 200, { button: 2, buttons: 2 });
    pointer(canvas, "pointermove", 200, 260, { button: 2, buttons: 2 });
    pointer(canvas, "pointerup", 200, 260, { button: 2 });
    const t2 = p.camera(0).target;
    key(doc, "ArrowLeft", true);
    const t3 = p.camera(0).target;
    check("right-drag and shift + arrow pan", Math.hypot(t2[0] - t1[0], t2[1] - t1[1], t2[2] - t1[2]) > 10 &&
          Math.hypot(t3[0] - t2[0], t3[1] - t2[1], t3[2] - t2[2]) > 10 && p.frame() === 301, show(t1) + " -> " + show(t2) + " -> " + show(t3));
    key(doc, "+");
    const zoomed = p.camera(0).zoom;
    key(doc, "0");
    const back = p.camera(0);
    check("+ zooms and 0 resets the view", zoomed > 1.2 && back.zoom === 1 && show(back.target) === show(t0), zoomed + ", " + show(back.target));

    // (h): the marker under the pointer is named; the names toggle names every marker.
    // The marker farthest on screen from the others, so that the pointer is nearest to it.
    const names = dataOf(doc).takes[0].names.filter((n) => p.screenOf(0, n));
    const apart = (n) => Math.min(...names.filter((m) => m !== n).map((m) => Math.hypot(p.screenOf(0, m).x - p.screenOf(0, n).x,
                                                                                        p.screenOf(0, m).y - p.screenOf(0, n).y)));
    const lone = names.reduce((a, b) => (apart(b) > apart(a) ? b : a));
    const at = p.screenOf(0, lone), rect = canvas.getBoundingClientRect(), label = doc.querySelector(".marker-label");
    pointer(canvas, "pointermove", rect.left + at.x + 3, rect.top + at.y - 2);
    check("hovering a marker shows its name", apart(lone) > 8 && !label.hidden && label.textContent === lone,
          lone + ": " + (label.hidden ? "hidden " : "") + label.textContent);
    pointer(canvas, "pointermove", rect.left + 2, rect.top + 2);
    check("the name goes when the pointer leaves the marker", label.hidden, label.textContent);
    const unnamed = image(canvas);
    doc.getElementById("labels").click();
    const named = p.drawn(0);
    check("the names checkbox names every marker drawn", named.names === named.markers && named.markers > 5 && changed(unnamed, image(canvas)) > 100,
          named.names + " names, " + named.markers + " markers");
    doc.getElementById("labels").click();

    // (i): the floor grid and the recording's axes, x red, y green, z blue.
    const scene = p.scene(0), axisPixels = ["#d62728", "#2ca02c", "#1f77b4"].map((hex) => {
      const d = image(canvas), rgb = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - rgb[0]) + Math.abs(d[i + 1] - rgb[1]) + Math.abs(d[i + 2] - rgb[2]) < 12) ++n;
      return n;
    });
    check("a floor grid and three coloured axes are drawn", scene.grid >= 4 && axisPixels.every((n) => n > 10) &&
          scene.axes.map((a) => a.axis).join("") === "xyz" && scene.up === "z", scene.grid + " grid lines, axis pixels " + axisPixels.join(", "));
    const gridded = image(canvas);
    doc.getElementById("grid").click();
    check("the floor checkbox hides the grid", p.drawn(0).grid === 0 && changed(gridded, image(canvas)) > 100, p.drawn(0).grid + " grid lines");
    doc.getElementById("grid").click();
    check("no model-output toggle for a take without model outputs", doc.getElementById("hidden-control").hidden, "");
  }

  // (j): events on the timeline, a tick for each, labelled; a click goes to the event's frame.
  {
    const f = document.getElementById("sentence"), d = f.contentDocument, q = f.contentWindow.gaplessPlayer;
    const ticks = [...d.querySelectorAll("#events .event")], names = ticks.map((e) => e.textContent);
    check("the spliced sentence's events are ticks on the timeline", ticks.length === expected.sentenceEvents &&
          ["cat", "Transition start", "Transition end"].every((n) => names.some((m) => m.endsWith(n))), ticks.length + ": " + names.join(", "));
    const start = ticks.find((e) => e.textContent.endsWith("Transition start"));
    start.click();
    check("clicking an event goes to its frame", q.frame() === Number(start.dataset.frame), q.frame() + " vs " + start.dataset.frame);
  }

  // (k): links inferred from rigid distances draw an unknown set.
  {
    const f = document.getElementById("anonymous"), q = f.contentWindow.gaplessPlayer;
    q.setFrame(q.firstFrame + 50);
    check("an unknown set is drawn with its rigid links", q.links(0) >= 25 && q.drawn(0).links === q.links(0),
          q.drawn(0).links + " of " + q.links(0) + " links drawn");
  }

  // (l): a walking Plug-in-Gait take: followed, every marker linked, model outputs hidden until asked for.
  if (expected.data) {
    const f = document.getElementById("pig"), d = f.contentDocument, q = f.contentWindow.gaplessPlayer, take = dataOf(d).takes[0];
    const rows = [0, Math.floor(take.frames / 2), take.frames - 1], where = [];
    const followed = q.camera(0).follow && rows.every((r) => {
      q.setFrame(q.firstFrame + r);
      const t = q.camera(0).target, box = boxOf(take, r);
      where.push(show(t) + " in " + showBox(box));
      return inside(t, box);
    });
    check("a walking subject is followed: the target is inside the subject's box in every frame", followed, where.join("; "));
    q.setFollow(false);
    q.setFrame(q.firstFrame);
    const still = q.camera(0).target;
    q.setFrame(q.firstFrame + take.frames - 1);
    check("without follow the camera stays", show(q.camera(0).target) === show(still), show(still));
    q.setFollow(true);
    const drawn = q.drawn(0), shown = take.names.length - take.hidden.length;
    check("the Plug-in-Gait figure is linked and hides its model outputs and axis points",
          q.hiddenCount(0) === 156 && drawn.markers <= shown && drawn.links >= 40, drawn.markers + " markers, " + drawn.links + " links, " +
          q.hiddenCount(0) + " hidden");
    d.getElementById("hidden").click();
    check("the model-outputs checkbox shows them", q.drawn(0).markers > drawn.markers && !d.getElementById("hidden-control").hidden,
          drawn.markers + " -> " + q.drawn(0).markers);
    d.getElementById("hidden").click();
    const ticks = d.querySelectorAll("#events .event");
    check("the take's events are ticks on the timeline", ticks.length === expected.pigEvents && /Foot Strike/.test(ticks[0].textContent),
          ticks.length + " ticks, " + expected.pigEvents + " events");
    const r = document.getElementById("real").contentWindow.gaplessPlayer.scene(0);
    check("a y-up take's floor and axes are y-up", r.up === "y" && r.axes.map((a) => a.axis).join("") === "zxy" && r.grid >= 4,
          r.up + ", " + r.axes.map((a) => a.axis).join(""));
  }

  // (f): nothing was fetched.
  const fetched = [one, two, ...others].flatMap((f) => f.contentWindow.performance.getEntriesByType("resource").map((e) => e.name));
  check("the pages make no requests", fetched.length === 0, fetched.join(" ") || "none");
  const csp = doc.querySelector('meta[http-equiv="Content-Security-Policy"]');
  check("the page forbids requests", !!csp && /default-src 'none'/.test(csp.content), csp && csp.content);
}
run().catch((e) => check("the test ran", false, String(e && e.stack || e)))
     .finally(() => { document.getElementById("results").textContent = lines.join("\n") + "\nDONE"; });
</script>
</body></html>
HTML

# What the pages must show, from gapless info.
python3 - "$work" "$([ -f "$work/pig.html" ] && [ -f "$work/real.html" ] && echo 1 || echo 0)" <<'PY'
import json, os, sys
work, data = sys.argv[1], sys.argv[2] == "1"
count = lambda f: len(json.load(open(os.path.join(work, f)))["events"]) if data or "sentence" in f else 0
open(os.path.join(work, "expected.js"), "w").write("window.expected = " + json.dumps(
    {"data": data, "sentenceEvents": count("sentence.info.json"), "pigEvents": count("pig.info.json")}) + ";\n")
PY

started=$(date +%s)
timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --allow-file-access-from-files \
  --user-data-dir="$work/profile" --window-size=1280,1200 --virtual-time-budget=30000 \
  --dump-dom "file://$work/wrapper.html" >"$work/dom.html" 2>"$work/chromium.err"
rc=$?
results=$(sed -n '/<pre id="results">/,/<\/pre>/p' "$work/dom.html")
if [ $rc -ne 0 ] || ! grep -q '^DONE' <<<"$results"; then
  failed=$((failed + 1))
  echo "FAILED: the browser test did not finish (chromium exit $rc)"
  tail -n 20 "$work/chromium.err"; head -c 2000 "$work/dom.html"
fi
while IFS= read -r line; do
  case $line in
    *PASS\ *) passed=$((passed + 1)) ;;
    *FAIL\ *) failed=$((failed + 1)); echo "FAILED: ${line#*FAIL }" ;;
  esac
done <<<"$results"
echo "browser checks took $(( $(date +%s) - started )) s"

finish
