"""Imports sigcl's BVH and glTF into Blender and checks them, the way a user would open them.

Run headless:
  blender -b --factory-startup --python-exit-code 1 --python tests/render/blender_import.py -- \
      OUT.bvh OUT.glb OUT.json

Checks, for each file: one armature with the 55 SMPL-X joints as bones, an action spanning the
summary's "frames", and an upright body in the first frame (head above pelvis, by at least
0.3 m, in Blender's Z-up world).

Debian 12's Blender 3.4 BVH importer opens files with mode 'rU', which its Python 3.11 refuses;
this script shadows `open` inside that add-on module at run time (no system file is edited).
"""
import builtins
import json
import sys

import bpy

JOINTS = 55
MIN_HEAD_ABOVE_PELVIS = 0.3  # metres: an SMPL-X head sits ~0.6 m above the pelvis


def fail(msg):
    print("blender_import: FAIL: " + msg)
    sys.exit(1)


def patch_bvh_open():
    import io_anim_bvh.import_bvh as import_bvh

    def open_without_u(path, mode="r", *args, **kwargs):
        return builtins.open(path, mode.replace("U", ""), *args, **kwargs)

    import_bvh.open = open_without_u


def clear_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.render.fps = 30


def only_armature(label):
    arms = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
    if len(arms) != 1:
        fail(f"{label}: expected one armature, got {len(arms)}")
    return arms[0]


def check(label, frames, first_frame):
    arm = only_armature(label)
    bones = len(arm.data.bones)
    if bones != JOINTS:
        fail(f"{label}: expected {JOINTS} bones, got {bones}")
    action = arm.animation_data.action if arm.animation_data else None
    if action is None:
        fail(f"{label}: the armature has no action")
    start, end = action.frame_range
    span = int(round(end - start)) + 1
    if span != frames:
        fail(f"{label}: expected {frames} frames, the action spans {span} ({start}..{end})")
    bpy.context.scene.frame_set(int(first_frame))
    world = arm.matrix_world
    head = (world @ arm.pose.bones["head"].head).z
    pelvis = (world @ arm.pose.bones["pelvis"].head).z
    if head - pelvis < MIN_HEAD_ABOVE_PELVIS:
        fail(f"{label}: not upright: head z {head:.3f} m, pelvis z {pelvis:.3f} m")
    print(f"blender_import: {label}: {bones} bones, {span} frames, head {head - pelvis:.3f} m "
          "above pelvis")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) != 3:
        fail("usage: ... -- OUT.bvh OUT.glb OUT.json (generate's summary)")
    bvh, glb = argv[0], argv[1]
    with builtins.open(argv[2]) as f:
        frames = int(json.load(f)["frames"])
    patch_bvh_open()

    clear_scene()
    bpy.ops.import_anim.bvh(filepath=bvh, axis_forward="-Z", axis_up="Y", frame_start=1,
                            use_fps_scale=False, update_scene_fps=False)
    check("BVH", frames, 1)

    clear_scene()
    bpy.ops.import_scene.gltf(filepath=glb)
    arm = only_armature("glTF")
    start = arm.animation_data.action.frame_range[0] if arm.animation_data else 0
    check("glTF", frames, start)
    print("blender_import: OK")


main()
