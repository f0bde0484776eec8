# SPDX-License-Identifier: MIT
"""Renders poses of a BVH file on the armature Blender's own importer makes of it, headless.

    blender -b --factory-startup --python examples/blender/render_bvh.py -- FILE.bvh OUT.png|OUT.jpg FRAME... \
        [--labels A,B,...] [--scale 0.001] [--size 1600x600] [--samples 32] [--report OUT.json]

FRAMEs are Blender frames (the importer puts the file's first frame at Blender frame 1). The file
is imported as tests/blender/import_bvh.py imports it (blender_bvh.import_bvh: default axes, the
scene at the file's rate; --scale 0.001 for a file in mm, as `gapless bvh` writes by default).
An armature does not render, so at each FRAME the script reads every pose bone's head and tail
where Blender's pose puts them and builds a tapered rod between them and a ball at each joint;
the poses stand side by side, left to right, each with its label (default: "frame N") under it.
The camera looks at the subject from the front (the side its limbs reach to: the mean of the
joints' offsets from the root along the horizontal axis across the shoulders), on a grey floor,
rendered by Cycles on the CPU.

--report writes JSON: the bones, the frames and labels drawn, the image's size, the seconds the
render took, and the fraction of coloured pixels (the poses are coloured, the rest grey: the
subject is in the picture). Exits 0 on success, 1 on any error (the traceback on stderr).
"""
import builtins
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_bvh  # noqa: E402

BACKGROUND = (0.75, 0.75, 0.75)
POSE_COLOURS = [(0.12, 0.35, 0.75), (0.85, 0.45, 0.10), (0.15, 0.60, 0.30), (0.70, 0.15, 0.45),
                (0.45, 0.35, 0.70), (0.55, 0.55, 0.15)]


def arguments():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    options = {"--labels": "", "--scale": "0.001", "--size": "1600x600", "--samples": "32", "--report": ""}
    for key in list(options):
        if key in argv:
            at = argv.index(key)
            options[key] = argv[at + 1]
            del argv[at:at + 2]
    if len(argv) < 3:
        raise SystemExit("usage: blender -b --factory-startup --python render_bvh.py -- FILE.bvh OUT.png FRAME... "
                         "[--labels A,B,...] [--scale S] [--size WxH] [--samples N] [--report OUT.json]")
    frames = [int(f) for f in argv[2:]]
    labels = options["--labels"].split(",") if options["--labels"] else ["frame %d" % f for f in frames]
    if len(labels) != len(frames):
        raise SystemExit("render_bvh.py: %d labels for %d frames" % (len(labels), len(frames)))
    width, height = (int(v) for v in options["--size"].lower().split("x"))
    return (argv[0], argv[1], frames, labels, float(options["--scale"]), width, height, int(options["--samples"]),
            options["--report"])


def material(bpy, name, colour, roughness=0.5):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*colour, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    return m


def poses(bpy, armature, frames):
    """Each frame's segments as (from, to) world positions, from Blender's own pose: a joint's
    parent joint to the joint (the BVH OFFSET: the skeleton's own bones), and the bone of a joint
    without children (its end site). The root first, from its head to its head."""
    out = []
    for frame in frames:
        bpy.context.scene.frame_set(frame)
        world = armature.matrix_world
        segments = []
        for b in armature.pose.bones:
            segments.append((world @ (b.parent.head if b.parent else b.head), world @ b.head))
            if not b.children:
                segments.append((world @ b.head, world @ b.tail))
        out.append(segments)
    return out


def facing(bpy, mathutils, armature, frame):
    """The subject's right and forward at `frame`, horizontal and unit, from the root bone's pose:
    the BVH rest pose faces +Z with its right on -X (`gapless bvh`), which Blender's import turns
    into facing -Y with its right on -X in the armature's space."""
    bpy.context.scene.frame_set(frame)
    root = armature.pose.bones[0]
    turn = (armature.matrix_world @ root.matrix @ root.bone.matrix_local.inverted()).to_3x3()
    right = turn @ mathutils.Vector((-1, 0, 0))
    forward = turn @ mathutils.Vector((0, -1, 0))
    right.z = forward.z = 0
    if right.length < 1e-6 or forward.length < 1e-6:
        return mathutils.Vector((1, 0, 0)), mathutils.Vector((0, -1, 0))
    return right.normalized(), forward.normalized()


def main():
    import bpy
    import mathutils
    path, out_path, frames, labels, scale, width, height, samples, report_path = arguments()
    # The factory scene's cube, light and camera out of the way.
    for thing in list(bpy.data.objects):
        bpy.data.objects.remove(thing, do_unlink=True)
    armature = blender_bvh.import_bvh(path, scale)
    armature.hide_render = True
    drawn = poses(bpy, armature, frames)
    bpy.context.scene.frame_set(frames[0])

    # The camera looks at the first pose's front; the poses stand side by side along the picture's
    # left-to-right (the subject's right as the camera sees it: its left), one body width apart,
    # each with its root above the same spot, on a floor just below the lowest joint.
    subject_right, front = facing(bpy, mathutils, armature, frames[0])
    across = -subject_right
    up = mathutils.Vector((0, 0, 1))
    low = min(min(h.z, t.z) for bones in drawn for h, t in bones)
    widths = [max(p.dot(across) for b in bones for p in b) - min(p.dot(across) for b in bones for p in b) for bones in drawn]
    tall = max(max(h.z, t.z) for bones in drawn for h, t in bones) - low
    step = max(max(widths) * 1.15, 0.45 * tall)
    unit = tall / 1.7  # a body's height as the unit of thickness: the same picture in mm or m

    floor = material(bpy, "floor", (0.35, 0.35, 0.35), 0.9)
    label_colour = material(bpy, "label", (0.05, 0.05, 0.05))
    placed = []
    for k, (bones, label) in enumerate(zip(drawn, labels)):
        root = bones[0][0]
        shift = across * (k * step) - mathutils.Vector((root.x, root.y, low - 0.05 * tall))
        colour = material(bpy, "pose %d" % k, POSE_COLOURS[k % len(POSE_COLOURS)], 0.4)
        for h, t in bones:
            a, b = h + shift, t + shift
            length = (b - a).length
            placed += [a, b]
            if length < 1e-6:
                continue
            radius = min(0.012 * unit, 0.18 * length)
            bpy.ops.mesh.primitive_cone_add(vertices=16, radius1=radius, radius2=0.6 * radius, depth=length,
                                            location=(a + b) / 2)
            rod = bpy.context.active_object
            rod.rotation_mode = "QUATERNION"
            rod.rotation_quaternion = mathutils.Vector((0, 0, 1)).rotation_difference((b - a).normalized())
            rod.data.materials.append(colour)
            bpy.ops.mesh.primitive_uv_sphere_add(segments=16, ring_count=8, radius=1.15 * radius, location=a)
            bpy.context.active_object.data.materials.append(colour)
        # Upright under the pose, facing the camera.
        bpy.ops.object.text_add(location=across * (k * step) + front * (0.2 * tall) + up * (0.005 * tall))
        text = bpy.context.active_object
        text.data.body = label
        text.data.align_x = "CENTER"
        text.data.size = 0.06 * tall
        text.matrix_world = mathutils.Matrix.Translation(text.location) @ mathutils.Matrix(
            (across, up, front)).transposed().to_4x4()
        text.data.materials.append(label_colour)

    centre = sum(placed, mathutils.Vector()) / len(placed)
    span = (len(drawn) - 1) * step + max(widths)
    bpy.ops.mesh.primitive_plane_add(size=1, location=(centre.x, centre.y, 0))
    plane = bpy.context.active_object
    plane.scale = (4 * span + 4 * tall, 4 * span + 4 * tall, 1)
    plane.data.materials.append(floor)

    # The camera in front, a little above, framing every pose.
    scene = bpy.context.scene
    bpy.ops.object.camera_add()
    camera = bpy.context.active_object
    camera.data.lens = 50
    aim = mathutils.Vector((centre.x, centre.y, 0.45 * tall))
    aspect = width / height
    fov = 2 * math.atan(camera.data.sensor_width / 2 / camera.data.lens)  # horizontal
    distance = 1.0 * max((span + 0.3 * tall) / 2 / math.tan(fov / 2), 1.45 * tall / 2 / math.tan(fov / 2) * aspect)
    camera.location = aim + front * distance + mathutils.Vector((0, 0, 0.25 * distance))
    camera.rotation_mode = "QUATERNION"
    camera.rotation_quaternion = (aim - camera.location).to_track_quat("-Z", "Y")
    scene.camera = camera
    bpy.ops.object.light_add(type="SUN", location=camera.location)
    sun = bpy.context.active_object
    sun.data.energy = 1.6
    sun.rotation_mode = "QUATERNION"
    sun.rotation_quaternion = (aim - (aim + front * distance + across * distance + mathutils.Vector((0, 0, 2 * distance)))
                               ).to_track_quat("-Z", "Y")

    world = bpy.data.worlds.new("background")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (*BACKGROUND, 1)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
    scene.world = world
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    scene.view_settings.view_transform = "Standard"
    # PNG, or JPEG (quality 90) for a name ending in .jpg: a path-traced picture's noise makes a
    # PNG of it large (1 MB at 1600 x 600), a JPEG a tenth of that.
    if out_path.lower().endswith((".jpg", ".jpeg")):
        scene.render.image_settings.file_format = "JPEG"
        scene.render.image_settings.quality = 90
    else:
        scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = os.path.abspath(out_path)
    started = time.monotonic()
    bpy.ops.render.render(write_still=True)
    render_seconds = time.monotonic() - started

    if report_path:
        image = bpy.data.images.load(os.path.abspath(out_path))
        pixels = list(image.pixels)
        count = len(pixels) // 4
        # The poses are coloured, the floor, background and labels grey: a coloured pixel is the subject.
        coloured = sum(1 for i in range(0, len(pixels), 4) if max(pixels[i:i + 3]) - min(pixels[i:i + 3]) > 0.15)
        with builtins.open(report_path, "w", encoding="utf-8") as out:
            json.dump({"blender": bpy.app.version_string, "bones": len(armature.pose.bones), "frames": frames,
                       "labels": labels, "size": list(image.size), "render_seconds": render_seconds,
                       "subject_fraction": coloured / count}, out, indent=1)
    print("render_bvh.py: wrote %s (%d poses of %d bones, %.1f s)" % (out_path, len(drawn), len(armature.pose.bones),
                                                                    render_seconds))


blender_bvh.run(main)
