#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""An independent reader of a C3D file's events, for the CLI tests: it decodes the header and
the parameter section with nothing but the C3D File Format User Guide (c3d.org) and prints, as
JSON, the first frame, the rate, the EVENT group's events (context, label, description, time,
frame) and the header's event table. Intel and MIPS files; written apart from the project's
C++ reader, so that the two can check each other."""
import json
import struct
import sys


def read(path):
    b = open(path, "rb").read()
    param_block = b[0]
    start = (param_block - 1) * 512
    processor = b[start + 3]
    if processor not in (84, 86):
        raise SystemExit(f"{path}: processor type {processor}: this reader knows Intel (84) and MIPS (86)")
    e = "<" if processor == 84 else ">"
    first = struct.unpack_from(e + "H", b, 6)[0]
    rate = struct.unpack_from(e + "f", b, 20)[0]
    header_events = []
    if struct.unpack_from(e + "H", b, 298)[0] == 12345:
        for k in range(struct.unpack_from(e + "H", b, 300)[0]):
            header_events.append({"time_s": struct.unpack_from(e + "f", b, 304 + 4 * k)[0],
                                  "label": b[396 + 4 * k:400 + 4 * k].decode("latin-1").rstrip(" \0")})
    groups, params = {}, {}
    at = start + 4
    while True:
        n = struct.unpack_from("b", b, at)[0]
        gid = struct.unpack_from("b", b, at + 1)[0]
        if n == 0:
            break
        name = b[at + 2:at + 2 + abs(n)].decode("latin-1")
        offset_at = at + 2 + abs(n)
        offset = struct.unpack_from(e + "H", b, offset_at)[0]
        if gid < 0:
            groups[-gid] = name
        else:
            p = offset_at + 2
            kind = struct.unpack_from("b", b, p)[0]
            dims = list(b[p + 2:p + 2 + b[p + 1]])
            data = p + 2 + len(dims)
            count = 1
            for d in dims:
                count *= d
            size = abs(kind) * count
            raw = b[data:data + size]
            if kind == -1:
                width = dims[0] if dims else 1
                value = [raw[i:i + width].decode("latin-1").rstrip(" \0") for i in range(0, len(raw), width)] if width else []
            elif kind == 2:
                value = list(struct.unpack(e + "%dh" % count, raw))
            elif kind == 4:
                value = list(struct.unpack(e + "%df" % count, raw))
            else:
                value = list(raw)
            params[(gid, name)] = value
        if offset == 0:
            break
        at = offset_at + offset
    by_name = {(groups.get(g, ""), n): v for (g, n), v in params.items()}
    events = []
    used = by_name.get(("EVENT", "USED"), [0])[0]
    times = by_name.get(("EVENT", "TIMES"), [])
    for k in range(used):
        t = 60.0 * times[2 * k] + times[2 * k + 1]
        events.append({"context": by_name.get(("EVENT", "CONTEXTS"), [""] * used)[k],
                       "label": by_name[("EVENT", "LABELS")][k],
                       "description": by_name.get(("EVENT", "DESCRIPTIONS"), [""] * used)[k],
                       "time_s": t,
                       "frame": round(t * rate) + 1})
    return {"first_frame": first, "rate_hz": rate, "events": events, "header_events": header_events}


if __name__ == "__main__":
    print(json.dumps(read(sys.argv[1]), indent=1))
