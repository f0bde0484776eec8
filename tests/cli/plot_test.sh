#!/usr/bin/env bash
# End-to-end tests of `gapless plot`: the SVG parses, holds what the options ask for, never
# draws across a gap, is the same on every run, and the errors say what is wrong.
# Usage: plot_test.sh GAPLESS GAPLESS_DEMO_CLIP C3D_DATA_DIR
source "$(dirname "$0")/harness.sh" "$@"

# Reads the figures back: python3 "$svg" COMMAND FILE ARGS... exits non-zero with the reason.
svg=$work/svg_check.py
cat >"$svg" <<'PY'
import json, math, sys
import xml.etree.ElementTree as ET

NS = "{http://www.w3.org/2000/svg}"

def classes(e): return e.get("class", "").split()
def title(e):
    t = e.find(NS + "title")
    return None if t is None else t.text
def with_class(scope, name): return [e for e in scope.iter() if name in classes(e)]
def group(root, name):
    found = [g for g in root.iter(NS + "g") if title(g) == name]
    assert len(found) == 1, f"{len(found)} groups titled {name!r}"
    return found[0]
def runs(path):
    return [[tuple(map(float, p.split(","))) for p in run.split()] for run in path.get("d").split("M") if run.strip()]
def trace(panel, n):
    found = [e for e in with_class(panel, "trace") if f"input-{n}" in classes(e)]
    assert len(found) == 1, f"{len(found)} traces of input {n} in {title(panel)!r}"
    return found[0]

def time_axis(root, marker):
    """Seconds of a page x, from the tick labels under the marker's z panel."""
    ticks = [(float(t.get("x")), float(t.text)) for t in with_class(group(root, marker + " z"), "tick-label")
             if t.get("text-anchor") == "middle"]
    (x0, t0), (x1, t1) = min(ticks), max(ticks)
    return lambda x: t0 + (x - x0) * (t1 - t0) / (x1 - x0)

def well_formed(root):
    assert root.tag == NS + "svg", root.tag
    assert root.get("version") == "1.1"
    w, h = float(root.get("width")), float(root.get("height"))
    assert root.get("viewBox").split() == ["0", "0", root.get("width"), root.get("height")] and w > 0 and h > 0
    for e in root.iter():
        assert e.tag.startswith(NS), f"element {e.tag} outside the SVG namespace"
        assert e.tag[len(NS):] not in ("image", "use", "script", "style", "foreignObject"), e.tag
        for k, v in e.attrib.items():
            assert not k.endswith("href") and "url(" not in v, f"external reference {k}={v!r}"

def count(root, name, expected, scope=None):
    n = len(with_class(root if scope is None else group(root, scope), name))
    assert n == int(expected), f"{n} elements of class {name!r}, expected {expected}"

def no_bridge(root, marker, n, first, last, rate):
    """Frames first..last (first frame 1) are a gap: no vertex inside, no segment across, and
    the lines stop at the frame before and resume at the frame after."""
    seconds, dt = time_axis(root, marker), 1 / float(rate)
    t_first, t_last = (int(first) - 1) * dt, (int(last) - 1) * dt
    for axis in "xyz":
        lines = [[seconds(x) for x, _ in run] for run in runs(trace(group(root, f"{marker} {axis}"), n))]
        for run in lines:
            assert not any(t_first - dt / 4 < t < t_last + dt / 4 for t in run), f"a vertex inside the gap ({axis})"
            assert not any(a < t_first and b > t_last for a, b in zip(run, run[1:])), f"a segment across the gap ({axis})"
        assert any(abs(run[-1] - (t_first - dt)) < dt / 4 for run in lines), f"no line ends before the gap ({axis})"
        assert any(abs(run[0] - (t_last + dt)) < dt / 4 for run in lines), f"no line resumes after the gap ({axis})"

def band_at(root, marker, name, first, last, rate):
    seconds, dt = time_axis(root, marker), 1 / float(rate)
    t0, t1 = (int(first) - 1) * dt - dt / 2, (int(last) - 1) * dt + dt / 2
    for axis in "xyz":
        spans = [(seconds(float(r.get("x"))), seconds(float(r.get("x")) + float(r.get("width"))))
                 for r in with_class(group(root, f"{marker} {axis}"), name)]
        assert any(abs(a - t0) < dt / 4 and abs(b - t1) < dt / 4 for a, b in spans), \
            f"no {name} band over {t0:.3f}-{t1:.3f} s in {marker} {axis}: {spans}"

def span(root, marker, first, last, rate):
    """The first input's lines run from frame `first` to frame `last`, and no further."""
    seconds, dt = time_axis(root, marker), 1 / float(rate)
    for axis in "xyz":
        times = [seconds(x) for run in runs(trace(group(root, f"{marker} {axis}"), 1)) for x, _ in run]
        assert abs(min(times) - (int(first) - 1) * dt) < dt / 4 and abs(max(times) - (int(last) - 1) * dt) < dt / 4, \
            (min(times), max(times))

def marks_at(root, marker, rate, *ranges):
    """The filled marks of each panel sit on the frames of `ranges` ("FIRST-LAST"), one a frame."""
    seconds, dt = time_axis(root, marker), 1 / float(rate)
    frames = sorted(f for r in ranges for f in range(int(r.split("-")[0]), int(r.split("-")[1]) + 1))
    for axis in "xyz":
        marked = sorted(round(seconds(float(c.get("cx"))) / dt) + 1 for c in with_class(group(root, f"{marker} {axis}"), "filled"))
        assert marked == frames, f"{marker} {axis}: marks on frames {marked}, filled frames {frames}"

def transitions(root, annotations, marker):
    parts = [p for p in json.load(open(annotations))["parts"] if p["kind"] == "transition" and p["frames"] > 0]
    assert parts, "the annotations have no transition"
    rate = json.load(open(annotations))["rate_hz"]
    for axis in "xyz":
        count(root, "transition", len(parts), f"{marker} {axis}")
    for p in parts:
        band_at(root, marker, "transition", p["first_frame"], p["last_frame"], rate)
        labels = [t.text for t in with_class(group(root, marker + " x"), "transition-label")]
        assert f"transition {p['index'] + 1}" in labels, labels

def gap_bands(root, info):
    """Every marker drawn has one band per gap in each panel (input 1)."""
    gaps = {m["name"]: m["gaps"] for m in json.load(open(info))["gap_report"]}
    markers = [title(g) for g in with_class(root, "marker") if g.tag == NS + "g"]
    assert markers
    for m in markers:
        for axis in "xyz":
            n = len([e for e in with_class(group(root, f"{m} {axis}"), "gap") if "input-1" in classes(e)])
            assert n == gaps[m], f"{m} {axis}: {n} gap bands, {gaps[m]} gaps"

def thinned(root, marker, frames):
    """A long take: at most 4 vertices per pixel column in each line, fewer vertices than
    frames, and the extremes kept (the highest and lowest sample 5% of the value range inside
    the panel)."""
    for axis in "xyz":
        panel = group(root, f"{marker} {axis}")
        area = with_class(panel, "plot-area")[0]
        top, height = float(area.get("y")), float(area.get("height"))
        lines = runs(trace(panel, 1))
        points = [p for run in lines for p in run]
        assert len(points) < int(frames), f"{len(points)} vertices for {frames} frames"
        assert len(points) <= 4 * (float(area.get("width")) + 1), f"{len(points)} vertices"
        for run in lines:
            # Columns of the unrounded x: leave out vertices within the printed precision of an edge.
            columns = {}
            for x, _ in run:
                if 0.005 <= x - math.floor(x) < 0.995: columns[math.floor(x)] = columns.get(math.floor(x), 0) + 1
            assert max(columns.values()) <= 4, f"{max(columns.values())} vertices in one pixel column"
        pad = height * 0.05 / 1.1
        ys = [y for _, y in points]
        assert abs(min(ys) - (top + pad)) < 0.02 and abs(max(ys) - (top + height - pad)) < 0.02, (min(ys), max(ys))

def frame_axis(root, marker):
    """Frame number of a page x, from the frame labels under the marker's z panel."""
    ticks = [(float(t.get("x")), float(t.text)) for t in with_class(group(root, marker + " z"), "frame-label")]
    assert len(ticks) >= 3, f"{len(ticks)} frame labels"
    assert all(f == int(f) for _, f in ticks), ticks
    (x0, f0), (x1, f1) = min(ticks), max(ticks)
    return lambda x: f0 + (x - x0) * (f1 - f0) / (x1 - x0)

def frames_span(root, marker, first, last):
    """With --time frames: no seconds under the panels, and the first input's line runs from
    frame `first` to frame `last` as the frame labels read."""
    frame = frame_axis(root, marker)
    for axis in "xyz":
        panel = group(root, f"{marker} {axis}")
        assert not [t for t in with_class(panel, "tick-label") if t.get("text-anchor") == "middle"], "seconds labels"
        xs = [x for run in runs(trace(panel, 1)) for x, _ in run]
        assert abs(frame(min(xs)) - int(first)) < 0.25 and abs(frame(max(xs)) - int(last)) < 0.25, (frame(min(xs)), frame(max(xs)))

def both_axes(root, marker, first_frame, rate):
    """With --time both: seconds and frame labels under the z panel, and every frame label
    stands where the seconds say that frame is (frame = first + seconds x rate)."""
    seconds = time_axis(root, marker)
    labels = with_class(group(root, marker + " z"), "frame-label")
    assert len(labels) >= 3
    for t in labels:
        want = int(first_frame) + seconds(float(t.get("x"))) * float(rate)
        assert abs(float(t.text) - want) < 0.05, (t.text, want)

def projections(root, marker, front, side, top):
    """The paths' three projections are titled front, side and top with their axes, and share
    one scale (mm per pixel, the same on both axes of each)."""
    scales = []
    for name, axes in (("front", front), ("side", side), ("top", top)):
        g = group(root, f"{marker} {name} ({axes[0]}, {axes[1]})")
        titles = [t.text for t in with_class(g, "projection-title")]
        assert titles == [f"{name} ({axes[0]}, {axes[1]})"], titles
        ticks = with_class(g, "tick-label")
        h = sorted((float(t.get("x")), float(t.text)) for t in ticks if t.get("text-anchor") == "middle")
        v = sorted((float(t.get("y")), float(t.text)) for t in ticks if t.get("text-anchor") == "end")
        scales += [(h[-1][0] - h[0][0]) / (h[-1][1] - h[0][1]), (v[0][0] - v[-1][0]) / (v[-1][1] - v[0][1])]
    assert max(scales) - min(scales) < 1e-3 * max(scales), scales

def have_data(root):
    """Every trace of every marker drawn has points."""
    traces = with_class(root, "trace")
    assert traces and all(runs(t) for t in traces), [title(g) for g in with_class(root, "panel") if not runs(trace(g, 1))]

command, file, *args = sys.argv[1:]
root = ET.parse(file).getroot()
well_formed(root)
checks = {"count": count, "no-bridge": no_bridge, "band-at": band_at, "span": span, "transitions": transitions,
          "gap-bands": gap_bands, "marks-at": marks_at, "thinned": thinned, "frames-span": frames_span,
          "both-axes": both_axes, "projections": projections, "have-data": have_data}
if command != "well-formed":
    checks[command](root, *args)
PY

"$demo_clip" "$work/raw.c3d" >/dev/null || { echo "demo clip failed"; echo "0 passed, 1 failed"; exit 1; }
"$demo_clip" "$work/second.c3d" --seed 2 >/dev/null
cp "$work/raw.c3d" "$work/raw.copy"
"$gapless" info --json "$work/raw.c3d" >"$work/raw.json"
all=$(python3 -c 'import json,sys; print(",".join(m["name"] for m in json.load(open(sys.argv[1]))["gap_report"]))' "$work/raw.json")
# Linear fill leaves the leading and trailing gaps; its report lists every gap's frames.
"$gapless" fill --method linear --keep-implausible --list "$work/raw.c3d" "$work/filled.c3d" >"$work/fill.txt"
"$gapless" fill --edges hold --keep-implausible "$work/raw.c3d" "$work/held.c3d" >/dev/null
"$gapless" info --json "$work/filled.c3d" >"$work/filled.json"

# Trajectories.
check "plot writes well-formed SVG 1.1 of the hand markers by default" bash -c \
  "'$gapless' plot '$work/raw.c3d' -o '$work/default.svg' | grep -q '^wrote .*default.svg: trajectories of 1 marker' &&
   python3 '$svg' well-formed '$work/default.svg' && python3 '$svg' count '$work/default.svg' panel 3 &&
   python3 '$svg' count '$work/default.svg' trace 3 RHAND"
check "one panel per marker and axis, one trace per marker, axis and input" bash -c \
  "'$gapless' plot '$work/filled.c3d' '$work/raw.c3d' --markers RIDX3,RHAND,CLAV -o '$work/two.svg' >/dev/null &&
   python3 '$svg' count '$work/two.svg' panel 9 && python3 '$svg' count '$work/two.svg' trace 18 &&
   python3 '$svg' count '$work/two.svg' trace 2 'RIDX3 y'"
check "one gap band per gap, panel and marker: 30 gaps, 90 bands" bash -c \
  "'$gapless' plot '$work/raw.c3d' --markers '$all' -o '$work/all.svg' >/dev/null &&
   python3 '$svg' gap-bands '$work/all.svg' '$work/raw.json' && python3 '$svg' count '$work/all.svg' gap 90 &&
   python3 '$svg' count '$work/all.svg' panel 36 && python3 '$svg' count '$work/all.svg' trace 36"
check "a take without gaps has no gap band" bash -c \
  "'$gapless' plot '$work/held.c3d' --markers '$all' -o '$work/held.svg' >/dev/null && python3 '$svg' count '$work/held.svg' gap 0"
check "gap bands of each input, in its own class" bash -c \
  "'$gapless' plot '$work/filled.c3d' '$work/raw.c3d' --markers '$all' -o '$work/both.svg' >/dev/null &&
   python3 '$svg' gap-bands '$work/both.svg' '$work/filled.json' && python3 '$svg' count '$work/both.svg' input-2 $((90 + 36))"
gap=$(grep -E '^  filled RIDX3 frames ' "$work/fill.txt" | head -1 | sed -E 's/.*frames ([0-9]+)-([0-9]+) .*/\1 \2/')
check "lines stop at a gap and resume after it, never across (RIDX3 frames ${gap/ /-})" \
  python3 "$svg" no-bridge "$work/two.svg" RIDX3 2 $gap 100
check "the gap band covers the gap's frames" python3 "$svg" band-at "$work/two.svg" RIDX3 gap $gap 100
filled=$(grep -E '^  filled RHAND frames ' "$work/fill.txt" | sed -E 's/.*\(([0-9]+) frames.*/\1/' | awk '{n += $1} END {print n}')
filled_frames=$(grep -E '^  filled RHAND frames ' "$work/fill.txt" | sed -E 's/.*frames ([0-9]+-[0-9]+) .*/\1/' | tr '\n' ' ')
check "--raw marks each filled sample once per panel ($filled for RHAND)" bash -c \
  "'$gapless' plot '$work/filled.c3d' --raw '$work/raw.c3d' -o '$work/raw-marks.svg' >/dev/null &&
   python3 '$svg' count '$work/raw-marks.svg' filled $filled 'RHAND x' &&
   python3 '$svg' count '$work/raw-marks.svg' filled $((3 * filled)) &&
   python3 '$svg' marks-at '$work/raw-marks.svg' RHAND 100 $filled_frames"
check "no filled marks without --raw" python3 "$svg" count "$work/two.svg" filled 0
"$gapless" splice --method spline "$work/raw.c3d" "$work/second.c3d" -o "$work/spliced.c3d" \
  --annotations "$work/spliced.json" >/dev/null
check "--annotations shades and labels each transition of a gapless splice run" bash -c \
  "'$gapless' plot '$work/spliced.c3d' '$work/raw.c3d' --annotations '$work/spliced.json' --labels spliced,natural \
     --title 'RHAND <spliced> & \"natural\"' -o '$work/spliced.svg' >/dev/null &&
   python3 '$svg' transitions '$work/spliced.svg' '$work/spliced.json' RHAND &&
   grep -q '<title>RHAND &lt;spliced&gt; &amp; &quot;natural&quot;</title>' '$work/spliced.svg' &&
   grep -q '>natural</text>' '$work/spliced.svg'"
"$gapless" splice --no-trim --no-align --frames 25 --method spline "$work/raw.c3d" "$work/second.c3d" -o "$work/ab.c3d" \
  --annotations "$work/ab.json" >/dev/null
check "the transition band covers the transition's frames (601-625 of A, 25 frames, B)" bash -c \
  "'$gapless' plot '$work/ab.c3d' --annotations '$work/ab.json' -o '$work/ab.svg' >/dev/null &&
   python3 '$svg' band-at '$work/ab.svg' RHAND transition 601 625 100 && python3 '$svg' count '$work/ab.svg' transition 3"
check "no transition band without --annotations" python3 "$svg" count "$work/two.svg" transition 0
check "--range draws only those frames" bash -c \
  "'$gapless' plot '$work/raw.c3d' --range 101:300 -o '$work/range.svg' >/dev/null &&
   python3 '$svg' well-formed '$work/range.svg' &&
   python3 '$svg' span '$work/range.svg' RHAND 101 300 100"
check "the same input gives the same bytes" bash -c \
  "'$gapless' plot '$work/filled.c3d' '$work/raw.c3d' --raw '$work/raw.c3d' --markers RIDX3,RHAND -o '$work/again1.svg' >/dev/null &&
   '$gapless' plot '$work/filled.c3d' '$work/raw.c3d' --raw '$work/raw.c3d' --markers RIDX3,RHAND -o '$work/again2.svg' >/dev/null &&
   cmp '$work/again1.svg' '$work/again2.svg' &&
   '$gapless' plot '$work/spliced.c3d' --kind paths --annotations '$work/spliced.json' -o '$work/again3.svg' >/dev/null &&
   '$gapless' plot '$work/spliced.c3d' --kind paths --annotations '$work/spliced.json' -o '$work/again4.svg' >/dev/null &&
   cmp '$work/again3.svg' '$work/again4.svg'"
inputs=(); for i in $(seq 16); do inputs+=("$work/raw.c3d"); done
"$gapless" splice --no-trim --no-align --frames 10 "${inputs[@]}" -o "$work/long.c3d" >/dev/null
check "a long take is thinned to 4 vertices per pixel column, extremes kept" bash -c \
  "'$gapless' plot '$work/long.c3d' -o '$work/long.svg' >/dev/null && python3 '$svg' thinned '$work/long.svg' RHAND 9750"

check "--time frames numbers the time axis in frames (--range 101:300: frames 101 to 300)" bash -c \
  "'$gapless' plot '$work/raw.c3d' --range 101:300 --time frames -o '$work/frames.svg' >/dev/null &&
   python3 '$svg' frames-span '$work/frames.svg' RHAND 101 300 && grep -q '>frame</text>' '$work/frames.svg'"
check "--time both: seconds and frame numbers, each frame label where its time is" bash -c \
  "'$gapless' plot '$work/raw.c3d' --range 101:300 --time both -o '$work/both-time.svg' >/dev/null &&
   python3 '$svg' both-axes '$work/both-time.svg' RHAND 1 100 && python3 '$svg' span '$work/both-time.svg' RHAND 101 300 100"
check "seconds alone by default: no frame labels" python3 "$svg" count "$work/range.svg" frame-label 0
fails_with "--time takes seconds, frames or both" "--time" "$gapless" plot "$work/raw.c3d" --time minutes -o "$work/x.svg"

# Paths.
check "--kind paths: three projections per marker, one trace per projection and input" bash -c \
  "'$gapless' plot '$work/spliced.c3d' '$work/raw.c3d' --kind paths --markers RHAND,RIDX3 --annotations '$work/spliced.json' \
     -o '$work/paths.svg' >/dev/null &&
   python3 '$svg' well-formed '$work/paths.svg' && python3 '$svg' count '$work/paths.svg' projection 6 &&
   python3 '$svg' count '$work/paths.svg' trace 12 && python3 '$svg' count '$work/paths.svg' start 12 &&
   python3 '$svg' count '$work/paths.svg' end 12 && python3 '$svg' count '$work/paths.svg' transition 1 'RHAND top (x, y)' &&
   python3 '$svg' count '$work/paths.svg' panel 0"
check "--kind paths: titled front (x, z), side (y, z), top (x, y), one scale for all three" \
  python3 "$svg" projections "$work/paths.svg" RHAND xz yz xy
check "--kind paths: equal aspect (the same mm per pixel on both axes)" python3 -c "
import xml.etree.ElementTree as ET
NS = '{http://www.w3.org/2000/svg}'
root = ET.parse('$work/paths.svg').getroot()
for g in root.iter(NS + 'g'):
    if 'projection' not in g.get('class', '').split(): continue
    ticks = [t for t in g.iter(NS + 'text') if 'tick-label' in t.get('class', '')]
    h = sorted((float(t.get('x')), float(t.text)) for t in ticks if t.get('text-anchor') == 'middle')
    v = sorted((float(t.get('y')), float(t.text)) for t in ticks if t.get('text-anchor') == 'end')
    sh = (h[-1][0] - h[0][0]) / (h[-1][1] - h[0][1]); sv = (v[0][0] - v[-1][0]) / (v[-1][1] - v[0][1])
    assert abs(sh - sv) < 1e-3 * sh, (g.find(NS + 'title').text, sh, sv)
"

# Errors.
fails_with "an unknown marker is named, with the nearest names" '--markers: no marker NOPE in .*raw.c3d; nearest: ' \
  "$gapless" plot "$work/raw.c3d" --markers RHAND,NOPE -o "$work/x.svg"
fails_with "a missing input" "no such file" "$gapless" plot "$work/absent.c3d" -o "$work/x.svg"
fails_with "missing annotations" "no such file" "$gapless" plot "$work/raw.c3d" --annotations "$work/absent.json" -o "$work/x.svg"
# The demo clip at 120 Hz: POINT:RATE and the header's rate rewritten in the parameter section.
python3 - "$work/raw.c3d" "$work/rate120.c3d" <<'PY'
import struct, sys
data = bytearray(open(sys.argv[1], "rb").read())
end = (struct.unpack_from("<H", data, 16)[0] - 1) * 512  # where the point data starts
head = data[:end].replace(struct.pack("<f", 100.0), struct.pack("<f", 120.0))
open(sys.argv[2], "wb").write(head + data[end:])
PY
check "the rewritten take is at 120 Hz" bash -c "'$gapless' info '$work/rate120.c3d' | grep -q '^rate:     120 Hz'"
fails_with "takes at two rates: both are named" "rate120.c3d is at 120 Hz but .*raw.c3d is at 100 Hz" \
  "$gapless" plot "$work/raw.c3d" "$work/rate120.c3d" -o "$work/x.svg"
fails_with "--raw at another rate" "rate120.c3d is at 120 Hz" \
  "$gapless" plot "$work/raw.c3d" --raw "$work/rate120.c3d" -o "$work/x.svg"
fails_with "--range outside the take" "outside the take's frames 1:600" "$gapless" plot "$work/raw.c3d" --range 500:900 -o "$work/x.svg"
fails_with "--range that is not FIRST:LAST" "is not FIRST:LAST" "$gapless" plot "$work/raw.c3d" --range 500 -o "$work/x.svg"
fails_with "--labels must name every input" "--labels gives 1 label for 2 inputs" \
  "$gapless" plot "$work/raw.c3d" "$work/second.c3d" --labels one -o "$work/x.svg"
fails_with "--raw is for trajectories" "--raw applies to --kind trajectories" \
  "$gapless" plot "$work/filled.c3d" --raw "$work/raw.c3d" --kind paths -o "$work/x.svg"
fails_with "annotations of another take" "transition 1 of .*ab.json.* (frames 601:625) is outside .*raw.c3d's frames 1:600" \
  "$gapless" plot "$work/raw.c3d" --annotations "$work/ab.json" -o "$work/x.svg"
fails_with "three inputs" "IN: At Most 2" "$gapless" plot "$work/raw.c3d" "$work/raw.c3d" "$work/raw.c3d" -o "$work/x.svg"
fails_with "plot refuses to overwrite an input" "refusing to overwrite" "$gapless" plot "$work/raw.c3d" -o "$work/raw.c3d"
fails_with "plot refuses to overwrite the second input" "refusing to overwrite" \
  "$gapless" plot "$work/raw.c3d" "$work/second.c3d" -o "$work/./second.c3d"
cp "$work/ab.json" "$work/ab.copy"
fails_with "plot refuses to overwrite the annotations" "refusing to overwrite" \
  "$gapless" plot "$work/ab.c3d" --annotations "$work/ab.json" -o "$work/ab.json"
check "the inputs are unchanged" bash -c "cmp '$work/raw.c3d' '$work/raw.copy' && cmp '$work/ab.json' '$work/ab.copy'"

if [ -d "$data" ]; then
  check "real sign-language take: its four hand markers, trajectories and paths" bash -c \
    "'$gapless' plot '$data/M1_02_v2_gest1_sample0.c3d' -o '$work/sign.svg' >/dev/null &&
     python3 '$svg' count '$work/sign.svg' panel 12 && python3 '$svg' count '$work/sign.svg' gap 0 &&
     '$gapless' plot '$data/M1_02_v2_gest1_sample0.c3d' --kind paths -o '$work/sign-paths.svg' >/dev/null &&
     python3 '$svg' count '$work/sign-paths.svg' projection 12"
  check "a y-up take's paths: front (z, y), side (x, y), top (z, x)" bash -c \
    "'$gapless' plot '$data/test1.c3d' --kind paths --markers RFIN -o '$work/yup.svg' | grep -q 'vertical axis y' &&
     python3 '$svg' projections '$work/yup.svg' RFIN zy xy zx"
  check "default markers have data: FunctionalLHip's empty wrist markers are passed over, and said so" bash -c \
    "'$gapless' plot '$data/FunctionalLHip.c3d' -o '$work/hip.svg' 2>'$work/hip.err' >/dev/null &&
     grep -q 'have no data' '$work/hip.err' && python3 '$svg' have-data '$work/hip.svg'"
  check "real take with many gaps: one band per gap of the marker drawn" bash -c \
    "'$gapless' info --json '$data/kinematics_basket_sprint.c3d' >'$work/sprint.json' &&
     '$gapless' plot '$data/kinematics_basket_sprint.c3d' -o '$work/sprint.svg' >/dev/null &&
     python3 '$svg' gap-bands '$work/sprint.svg' '$work/sprint.json'"
else
  echo "SKIPPED: real-recording plot checks ($data is absent)"
fi

finish
