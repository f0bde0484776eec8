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
  await Promise.all([loaded(one), loaded(two)]);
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

  // (f): nothing was fetched.
  const fetched = [one, two].flatMap((f) => f.contentWindow.performance.getEntriesByType("resource").map((e) => e.name));
  check("the pages make no requests", fetched.length === 0, fetched.join(" ") || "none");
  const csp = doc.querySelector('meta[http-equiv="Content-Security-Policy"]');
  check("the page forbids requests", !!csp && /default-src 'none'/.test(csp.content), csp && csp.content);
}
run().catch((e) => check("the test ran", false, String(e && e.stack || e)))
     .finally(() => { document.getElementById("results").textContent = lines.join("\n") + "\nDONE"; });
</script>
</body></html>
HTML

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
