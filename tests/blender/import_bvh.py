# SPDX-License-Identifier: MIT
"""Imports a BVH file with Blender's own importer and writes what Blender made of it as JSON.

Run headless:
    blender -b --factory-startup --python tests/blender/import_bvh.py -- FILE.bvh OUT.json FRAME... [--scale S]

FRAMEs are Blender frames (the importer puts the file's first frame at Blender frame 1).
The import is bpy.ops.import_anim.bvh with its default axis conversion (axis_forward='-Z',
axis_up='Y': BVH's Y up becomes Blender's Z up), global_scale S (default 1), and the two
options that make the scene follow the file (update_scene_fps, update_scene_duration).

OUT.json holds: the Blender version, the number and names of the bones (pose-bone order, which
is the file's joint order), the action's frame range, the scene's frame range, fps and fps_base,
the seconds the import took, and for each FRAME the world position (armature matrix_world @ the
pose bone's head, and @ its tail) of every bone, in Blender units.

Exits 0 on success, 1 on any error (with the traceback on stderr): Blender itself exits 0 when
a --python script raises, so the script exits explicitly.
"""
import builtins
import json
import os
import sys
import time

# Blender's importer and its Python 3.11 fix, shared with examples/blender/render_bvh.py.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "blender"))
import blender_bvh  # noqa: E402


def arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    scale = 1.0
    if "--scale" in argv:
        at = argv.index("--scale")
        scale = float(argv[at + 1])
        del argv[at:at + 2]
    if len(argv) < 2:
        raise SystemExit("usage: blender -b --factory-startup --python import_bvh.py -- FILE.bvh OUT.json FRAME... "
                         "[--scale S]")
    return argv[0], argv[1], [int(f) for f in argv[2:]], scale


def main():
    import bpy
    path, out_path, frames, scale = arguments()
    started = time.monotonic()
    armature = blender_bvh.import_bvh(path, scale)
    import_seconds = time.monotonic() - started
    scene = bpy.context.scene
    action = armature.animation_data.action if armature.animation_data else None
    report = {
        "blender": bpy.app.version_string,
        "python": "%d.%d.%d" % sys.version_info[:3],
        "global_scale": scale,
        "bones": len(armature.pose.bones),
        "bone_names": [b.name for b in armature.pose.bones],
        "frame_range": list(action.frame_range) if action else None,
        "scene_frame_range": [scene.frame_start, scene.frame_end],
        "fps": scene.render.fps,
        "fps_base": scene.render.fps_base,
        "import_seconds": import_seconds,
        "frames": {},
    }
    for frame in frames:
        scene.frame_set(frame)
        world = armature.matrix_world
        report["frames"][str(frame)] = [
            {"name": b.name, "head": list(world @ b.head), "tail": list(world @ b.tail)} for b in armature.pose.bones]
    with builtins.open(out_path, "w", encoding="utf-8") as out:
        json.dump(report, out, indent=1)


blender_bvh.run(main)
