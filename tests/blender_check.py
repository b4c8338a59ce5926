"""Reopened in Blender by tests/test_blender.cpp: what a scene.blend shows on each frame.

    blender -b DIR/scene.blend -P tests/blender_check.py -- OUT.json

OUT.json: {"frame_start", "frame_end", "camera": {"type", "ortho_scale"}, "render":
{"x", "y"}, "frames": {"N": [{"name", "vertices", "faces", "materials" (slot names),
"face_materials" (the face attribute's values), "slots_used" (material indices used),
"slot_of_face_material" (each material's slot, from the faces), "color_attributes",
"point_attributes" (name: type), "id_sum" (of the `id` attribute)}]}, "fps"}, the
meshes visible (hide_viewport and hide_render both off) on every frame of the range.
"""
import json
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
scene = bpy.context.scene
report = {"frame_start": scene.frame_start, "frame_end": scene.frame_end,
          "camera": {"type": scene.camera.data.type, "ortho_scale": scene.camera.data.ortho_scale},
          "render": {"x": scene.render.resolution_x, "y": scene.render.resolution_y},
          "frames": {}, "fps": scene.render.fps / scene.render.fps_base}
for frame in range(scene.frame_start, scene.frame_end + 1):
    scene.frame_set(frame)
    shown = []
    for obj in scene.objects:
        if obj.type != "MESH" or obj.hide_viewport or obj.hide_render:
            continue
        me = obj.data
        values = [0] * len(me.polygons)
        me.attributes["material"].data.foreach_get("value", values)
        slots = [0] * len(me.polygons)
        me.polygons.foreach_get("material_index", slots)
        ids = [0] * len(me.vertices)
        if "id" in me.attributes:
            me.attributes["id"].data.foreach_get("value", ids)
        slot_of = {}
        for v, s in zip(values, slots):
            slot_of.setdefault(str(v), set()).add(s)
        shown.append({"name": obj.name, "vertices": len(me.vertices), "faces": len(me.polygons),
                      "materials": [m.name for m in me.materials],
                      "face_materials": sorted(set(values)), "slots_used": sorted(set(slots)),
                      "slot_of_face_material": {k: sorted(v) for k, v in slot_of.items()},
                      "color_attributes": [a.name for a in me.color_attributes],
                      "id_sum": sum(ids),
                      "point_attributes": {a.name: a.data_type for a in me.attributes
                                           if a.domain == "POINT" and not a.name.startswith(".")
                                           and a.name not in ("position", "Col")}})
    report["frames"][str(frame)] = shown
with open(out, "w") as f:
    json.dump(report, f)
