# SPDX-License-Identifier: MIT
"""What the Blender scripts share (tests/blender/import_bvh.py, examples/blender/render_bvh.py):
Blender's own BVH importer, made to work on Debian's Blender 3.4, and the armature it makes.

Imported by those scripts from inside Blender (`blender -b --python SCRIPT`); not a script."""
import builtins
import sys
import traceback


def patch_python_311_open():
    """Blender 3.4's importer opens the file with mode 'rU', which Python 3.11 removed (Debian's
    blender 3.4 runs on the system's Python 3.11, where every BVH import then fails with
    "ValueError: invalid mode: 'rU'"). Give the importer's module an open() that drops the 'U'
    (universal newlines are the default in Python 3 anyway)."""
    import io_anim_bvh.import_bvh as importer
    with builtins.open(importer.__file__, encoding="utf-8") as source:
        uses_ru = "'rU'" in source.read()
    if uses_ru and sys.version_info >= (3, 11):
        def open_without_u(file, mode="r", *args, **kwargs):
            return builtins.open(file, mode.replace("U", ""), *args, **kwargs)
        importer.open = open_without_u
        print("blender_bvh.py: note: Blender's BVH importer opens files with mode 'rU', which Python %d.%d "
              "rejects; patched its open() to drop the 'U'" % sys.version_info[:2])


def import_bvh(path, scale):
    """Imports `path` with bpy.ops.import_anim.bvh, its default axis conversion (axis_forward='-Z',
    axis_up='Y': BVH's Y up becomes Blender's Z up), global_scale `scale`, and the scene set to
    the file's rate and length; returns the armature it made (the active object)."""
    import bpy
    patch_python_311_open()
    result = bpy.ops.import_anim.bvh(filepath=path, global_scale=scale, update_scene_fps=True,
                                     update_scene_duration=True)
    if result != {"FINISHED"}:
        raise RuntimeError("bpy.ops.import_anim.bvh returned %r" % (result,))
    armature = bpy.context.view_layer.objects.active
    if armature is None or armature.type != "ARMATURE":
        raise RuntimeError("the import made no active armature")
    return armature


def run(main):
    """Runs a script's main() inside Blender and exits 0 on success, 1 on any error with the
    traceback on stderr: Blender itself exits 0 when a --python script raises."""
    try:
        main()
    except SystemExit:
        raise
    except BaseException:
        traceback.print_exc()
        sys.exit(1)
    sys.exit(0)
