"""A ddmesh run as a Blender scene, optionally rendered with Cycles.

    blender -b -P scripts/blender_import.py -- DIR [--render [--frames 0,50,..]] [--samples N]
                                                   [--percent P]

(`ddmesh blender DIR` runs this.) Reads DIR/run.json and every DIR/frames/frame_NNNNN.ply and
writes DIR/scene.blend (atomically: a temporary name, then a rename):

- a mesh object `frame_NNNNN` per written frame, in the collection `ddmesh`, shown (keyframed
  hide_viewport and hide_render) from its frame until the next written frame, hidden on the
  others; the scene's frame range is that of the written frames, at the scene's frame_rate
  (default 24 frames a second);
- the PLY's per-vertex colors as the color attribute `Col` (points two objects share are
  magenta), its material as the face attribute `material` and as the material index of
  each face into the material slots, which are the same on every frame; its point ids as the
  point attribute `id` and its velocities (scene units a second) as `velocity`, the attribute
  Cycles' motion blur reads;
- a Blender material `ddmesh material N` per ddmesh material, of the scene's color (its
  viewport color; the render takes the vertex colors, as ddmesh's PNG pictures do), the back
  of a face transparent: where two materials touch, each material's face points out of it, so
  the camera sees the front of the right one and no flicker between the two;
- the orthographic camera of ddmesh's PNG pictures (run.json's "view"), a sun light from
  above its left shoulder, and a light gray world (the pictures' background) that lights
  the objects a little.

With --render, every written frame (or those of --frames) is rendered with Cycles on the CPU into
DIR/blender/frame_NNNNN.png (--samples, default 16; --percent of the PNG pictures' 960 by 720,
default 100).

Blender's own Python only (Debian's Blender has no numpy): ddmesh's binary PLY is parsed here
with byte slicing. Errors are one line on stderr and exit code 2, nothing written.
"""

import argparse
import json
import math
import os
import re
import sys
import time
from array import array

import bpy
from mathutils import Matrix, Vector

STARTED = time.time()  # the script's start (Blender's own start, about half a second, before)

PROGRAM = "blender_import"


class InputError(Exception):
    pass


def fail(message):
    print(f"{PROGRAM}: error: {message}", file=sys.stderr, flush=True)
    sys.exit(2)


def say(message):
    print(f"{PROGRAM}: {message}", flush=True)


# --- ddmesh's PLY -------------------------------------------------------------------------

PLY_TYPES = {"char": ("b", 1), "int8": ("b", 1), "uchar": ("B", 1), "uint8": ("B", 1),
             "short": ("h", 2), "int16": ("h", 2), "ushort": ("H", 2), "uint16": ("H", 2),
             "int": ("i", 4), "int32": ("i", 4), "uint": ("I", 4), "uint32": ("I", 4),
             "float": ("f", 4), "float32": ("f", 4), "double": ("d", 8), "float64": ("d", 8)}


def parse_header(data, path):
    """The elements of a binary little-endian PLY: [(name, count, [(property, type)])] and the
    offset of the body. A list property is (name, ("list", count type, index type))."""
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise InputError(f"{path}: not a PLY file")
    elements = []
    for line in data[:end].decode("ascii", "replace").split("\n")[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format":
            if words[1:] != ["binary_little_endian", "1.0"]:
                raise InputError(f"{path}: format {' '.join(words[1:])}, not ddmesh's "
                                 "binary_little_endian 1.0")
        elif words[0] == "element" and len(words) == 3 and words[2].isdigit():
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and elements and len(words) in (3, 5):
            if words[1] == "list":
                if words[2] not in PLY_TYPES or words[3] not in PLY_TYPES:
                    raise InputError(f"{path}: unknown type in '{line}'")
                elements[-1][2].append((words[4], ("list", words[2], words[3])))
            else:
                if words[1] not in PLY_TYPES:
                    raise InputError(f"{path}: unknown type in '{line}'")
                elements[-1][2].append((words[2], words[1]))
        else:
            raise InputError(f"{path}: cannot read the header line '{line}'")
    return elements, end + len(b"end_header\n")


def column(body, start, stride, count, offset, size):
    """Bytes [offset, offset + size) of each of `count` records of `stride` bytes from
    `start`, packed: byte slicing at C speed, no Python loop over the records."""
    out = bytearray(count * size)
    for b in range(size):
        out[b::size] = body[start + offset + b:start + count * stride:stride]
    return out


def interleave(columns, size, count):
    """Columns of `count` values of `size` bytes each, interleaved value by value."""
    k = len(columns)
    out = bytearray(count * size * k)
    for j, c in enumerate(columns):
        for b in range(size):
            out[j * size + b::k * size] = c[b::size]
    return out


def read_ply(path):
    """ddmesh's PLY frame: positions (array 'f', 3 a vertex), sRGB colors (bytes, 3 a vertex),
    triangles (array 'i', 3 a face), each face's material (array 'i'), and the point ids
    (array 'i') and velocities (array 'f', 3 a vertex) where the PLY has them (ddmesh since
    issue 29), else None. The material is a vertex property (ddmesh since issue 18) or a face
    property after the indices (before)."""
    with open(path, "rb") as f:
        data = f.read()
    elements, start = parse_header(data, path)
    names = [e[0] for e in elements]
    if names != ["vertex", "face"]:
        raise InputError(f"{path}: elements {names}, not ddmesh's vertex and face")
    (_, nv, vprops), (_, nf, fprops) = elements
    offsets, stride = {}, 0
    for name, kind in vprops:
        if isinstance(kind, tuple):
            raise InputError(f"{path}: a list property on the vertices")
        offsets[name] = (stride, kind)
        stride += PLY_TYPES[kind][1]
    for name, kind in (("x", "float"), ("y", "float"), ("z", "float"), ("red", "uchar"),
                       ("green", "uchar"), ("blue", "uchar")):
        if offsets.get(name, (0, None))[1] != kind:
            raise InputError(f"{path}: no {kind} vertex property {name}")
    if not fprops or fprops[0] != ("vertex_indices", ("list", "uchar", "int")):
        raise InputError(f"{path}: faces do not start with a uchar-counted int vertex_indices")
    face_stride, face_material = 13, None
    for name, kind in fprops[1:]:
        if isinstance(kind, tuple):
            raise InputError(f"{path}: a second list property on the faces")
        if name == "material" and kind in ("int", "int32"):
            face_material = face_stride
        face_stride += PLY_TYPES[kind][1]
    vertex_bytes = nv * stride
    if len(data) != start + vertex_bytes + nf * face_stride:
        raise InputError(f"{path}: {len(data)} bytes, not the {start + vertex_bytes + nf * face_stride} "
                         f"of {nv} vertices and {nf} triangles")
    fs = start + vertex_bytes
    if data[fs:fs + nf * face_stride:face_stride].count(3) != nf:
        raise InputError(f"{path}: a face that is not a triangle")
    co = array("f", interleave([column(data, start, stride, nv, offsets[a][0], 4)
                                for a in ("x", "y", "z")], 4, nv))
    rgb = interleave([column(data, start, stride, nv, offsets[c][0], 1)
                      for c in ("red", "green", "blue")], 1, nv)
    tri = array("i", column(data, fs, face_stride, nf, 1, 12))
    if face_material is not None:
        material = array("i", column(data, fs, face_stride, nf, face_material, 4))
    elif offsets.get("material", (0, None))[1] in ("int", "int32"):
        vm = array("i", column(data, start, stride, nv, offsets["material"][0], 4))
        material = array("i", (vm[v] for v in tri[0::3]))
    else:
        raise InputError(f"{path}: no int material property on the vertices or faces")
    if nf and (min(tri) < 0 or max(tri) >= nv):
        raise InputError(f"{path}: a face index out of the {nv} vertices")
    ids = velocity = None
    if offsets.get("id", (0, None))[1] in ("uint", "uint32"):
        ids = array("i", array("I", column(data, start, stride, nv, offsets["id"][0], 4)))
    if all(offsets.get(a, (0, None))[1] == "float" for a in ("vx", "vy", "vz")):
        velocity = array("f", interleave([column(data, start, stride, nv, offsets[a][0], 4)
                                          for a in ("vx", "vy", "vz")], 4, nv))
    return co, rgb, tri, material, ids, velocity


# --- the run folder -----------------------------------------------------------------------

def read_run(folder):
    """run.json and the written frames [(frame, path)] of a run folder."""
    if not os.path.isdir(folder):
        raise InputError(f"{folder}: no such folder")
    run_json = os.path.join(folder, "run.json")
    if not os.path.isfile(run_json):
        raise InputError(f"{folder}: not a ddmesh run (no run.json)")
    try:
        with open(run_json) as f:
            run = json.load(f)
    except ValueError as e:
        raise InputError(f"{run_json}: not valid JSON: {e}")
    if not isinstance(run, dict) or not isinstance(run.get("scene"), dict):
        raise InputError(f"{run_json}: not a ddmesh run.json (no scene)")
    # The colors and the camera are ddmesh's own (scene.cpp's palette, png.cpp's framing):
    # read, not computed again here.
    view = run.get("view")
    if not (isinstance(view, dict) and isinstance(view.get("materials"), dict) and
            isinstance(view.get("camera"), dict) and isinstance(view.get("domain"), dict)):
        raise InputError(f"{run_json}: no \"view\" (colors, camera, domain), which ddmesh writes "
                         "since issue 18: run the scene again with this ddmesh")
    frames_dir = os.path.join(folder, "frames")
    names = os.listdir(frames_dir) if os.path.isdir(frames_dir) else []
    frames = sorted((int(m.group(1)), os.path.join(frames_dir, n))
                    for n in names for m in [re.fullmatch(r"frame_(\d+)\.ply", n)] if m)
    if not frames:
        raise InputError(f"{folder}: no PLY frames in frames/ (run with --format ply, the default)")
    return run, frames


# --- the Blender scene --------------------------------------------------------------------

def make_material(material_id, color):
    """A material of the scene's color (viewport), rendering the vertex colors, back faces
    transparent."""
    mat = bpy.data.materials.new(f"ddmesh material {material_id}")
    mat.diffuse_color = (*color, 1.0)
    mat.use_nodes = True
    mat.use_backface_culling = True  # the viewport's counterpart of the transparent backs
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    bsdf = nodes.new("ShaderNodeBsdfPrincipled")
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.6
    bsdf.inputs["Specular"].default_value = 0.1
    vcol = nodes.new("ShaderNodeVertexColor")
    vcol.layer_name = ""  # the render color attribute: Cycles 3.4 finds "Col" by name, not "color"
    links.new(vcol.outputs["Color"], bsdf.inputs["Base Color"])
    geometry = nodes.new("ShaderNodeNewGeometry")
    transparent = nodes.new("ShaderNodeBsdfTransparent")
    mix = nodes.new("ShaderNodeMixShader")
    links.new(geometry.outputs["Backfacing"], mix.inputs["Fac"])
    links.new(bsdf.outputs["BSDF"], mix.inputs[1])
    links.new(transparent.outputs["BSDF"], mix.inputs[2])
    links.new(mix.outputs["Shader"], out.inputs["Surface"])
    return mat


SRGB_TO_FLOAT = [c / 255.0 for c in range(256)]


def make_mesh(name, mesh, slot_of, materials):
    co, rgb, tri, material, ids, velocity = mesh
    me = bpy.data.meshes.new(name)
    nv, nf = len(co) // 3, len(tri) // 3
    me.vertices.add(nv)
    me.vertices.foreach_set("co", co)
    me.loops.add(3 * nf)
    me.loops.foreach_set("vertex_index", tri)
    me.polygons.add(nf)
    me.polygons.foreach_set("loop_start", array("i", range(0, 3 * nf, 3)))
    me.polygons.foreach_set("loop_total", array("i", [3]) * nf)
    me.polygons.foreach_set("material_index", array("i", (slot_of[m] for m in material)))
    me.update(calc_edges=True)
    color = me.color_attributes.new("Col", "BYTE_COLOR", "POINT")  # the name Blender's importer gives
    rgba = array("f", [1.0]) * (4 * nv)
    for c in range(3):
        rgba[c::4] = array("f", (SRGB_TO_FLOAT[b] for b in rgb[c::3]))
    color.data.foreach_set("color_srgb", rgba)
    me.attributes.new("material", "INT", "FACE").data.foreach_set("value", material)
    if ids is not None:
        me.attributes.new("id", "INT", "POINT").data.foreach_set("value", ids)
    if velocity is not None:
        me.attributes.new("velocity", "FLOAT_VECTOR", "POINT").data.foreach_set("vector", velocity)
    for mat in materials:
        me.materials.append(mat)
    return me


def key_visibility(obj, shown_from, hidden_from, first):
    """Shown on frames [shown_from, hidden_from) (to the end when hidden_from is None)."""
    for frame, hidden in ((first, True), (shown_from, False), (hidden_from, True)):
        if frame is None or (hidden and frame == shown_from):
            continue
        obj.hide_viewport = obj.hide_render = hidden
        obj.keyframe_insert("hide_viewport", frame=frame)
        obj.keyframe_insert("hide_render", frame=frame)


def add_camera_and_light(scene, view):
    cam = view["camera"]
    lo, hi = Vector(view["domain"]["min"]), Vector(view["domain"]["max"])
    center, forward = Vector(cam["center"]), Vector(cam["forward"])
    right, up = Vector(cam["right"]), Vector(cam["up"])
    distance = 2 * (hi - lo).length + 1e-9
    # A camera looks along its local -Z with +Y up.
    rotation = Matrix((right, up, -forward)).transposed().to_4x4()
    data = bpy.data.cameras.new("ddmesh camera")
    data.type = "ORTHO"
    data.ortho_scale = 2 * max(cam["half_width"], cam["half_height"])
    data.clip_start, data.clip_end = distance * 1e-3, 2 * distance
    camera = bpy.data.objects.new("ddmesh camera", data)
    camera.matrix_world = Matrix.Translation(center - distance * forward) @ rotation
    scene.collection.objects.link(camera)
    scene.camera = camera
    # A sun from above the camera's left shoulder (the PNG pictures have a headlight, which
    # shades Cycles' soft light flat), and the world's ambient light.
    sun_data = bpy.data.lights.new("ddmesh sun", "SUN")
    sun_data.energy = 3.0
    sun_data.angle = math.radians(10)
    sun = bpy.data.objects.new("ddmesh sun", sun_data)
    travel = (forward + 0.5 * right - 0.6 * up).normalized()  # the light's direction
    sun.matrix_world = Matrix.Translation(center - distance * travel) @ \
        travel.to_track_quat("-Z", "Y").to_matrix().to_4x4()
    scene.collection.objects.link(sun)
    scene.render.resolution_x, scene.render.resolution_y = cam["width"], cam["height"]
    # The world: the PNG pictures' light gray (235) to the camera, dimmer as ambient light.
    world = bpy.data.worlds.new("ddmesh world")
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    nodes.clear()
    gray = (235 / 255) ** 2.2
    seen, ambient = nodes.new("ShaderNodeBackground"), nodes.new("ShaderNodeBackground")
    seen.inputs["Color"].default_value = (gray, gray, gray, 1)
    ambient.inputs["Color"].default_value = (1, 1, 1, 1)
    ambient.inputs["Strength"].default_value = 0.3
    path, mix = nodes.new("ShaderNodeLightPath"), nodes.new("ShaderNodeMixShader")
    out = nodes.new("ShaderNodeOutputWorld")
    links.new(path.outputs["Is Camera Ray"], mix.inputs["Fac"])
    links.new(ambient.outputs["Background"], mix.inputs[1])
    links.new(seen.outputs["Background"], mix.inputs[2])
    links.new(mix.outputs["Shader"], out.inputs["Surface"])
    scene.world = world


def add_frame(collection, frame, mesh, materials, slot_of):
    material = mesh[3]
    for m in set(material):
        if m not in slot_of:  # a material no object of the scene has: gray, a slot of its own
            slot_of[m] = len(materials)
            materials.append(make_material(m, (0.8, 0.8, 0.8)))
    name = f"frame_{frame:05d}"
    obj = bpy.data.objects.new(name, make_mesh(name, mesh, slot_of, materials))
    obj["ddmesh_frame"] = frame
    collection.objects.link(obj)
    return obj


def import_run(run, frames):
    """The run (run.json, its written frames [(frame, path)]) as the current scene."""
    view = run["view"]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.name = str(run["scene"].get("name", "ddmesh"))
    collection = bpy.data.collections.new("ddmesh")
    scene.collection.children.link(collection)
    colors = view["materials"]
    ids = sorted(int(k) for k in colors)
    materials = [make_material(m, colors[str(m)]) for m in ids]
    slot_of = {m: s for s, m in enumerate(ids)}
    t0 = time.time()
    objects, vertices, faces = [], 0, 0
    for frame, path in frames:
        mesh = read_ply(path)
        co = mesh[0]
        objects.append(add_frame(collection, frame, mesh, materials, slot_of))
        vertices += len(co) // 3
        faces += len(mesh[2]) // 3
        if len(objects) % 50 == 0:
            say(f"{len(objects)} of {len(frames)} frames read")
    first, last = frames[0][0], frames[-1][0]
    for k, obj in enumerate(objects):
        key_visibility(obj, frames[k][0], frames[k + 1][0] if k + 1 < len(frames) else None, first)
    scene.frame_start, scene.frame_end = first, last
    rate = float(run["scene"].get("frame_rate", 24))
    scene.render.fps = max(1, round(rate))
    scene.render.fps_base = scene.render.fps / rate
    scene.frame_set(first)
    add_camera_and_light(scene, view)
    say(f"read {len(objects)} frames, {vertices} vertices, {faces} faces in {time.time() - t0:.2f} s")
    return scene


def save_atomic(path):
    tmp = f"{path}.tmp{os.getpid()}.blend"
    try:
        bpy.ops.wm.save_as_mainfile(filepath=tmp, compress=True, check_existing=False)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def render(scene, folder, written, percent):
    scene.render.resolution_percentage = percent
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    out_dir = os.path.join(folder, "blender")
    os.makedirs(out_dir, exist_ok=True)
    t0 = time.time()
    for frame in written:
        scene.frame_set(frame)
        bpy.ops.render.render()
        path = os.path.join(out_dir, f"frame_{frame:05d}.png")
        tmp = f"{path}.tmp{os.getpid()}.png"
        bpy.data.images["Render Result"].save_render(tmp, scene=scene)
        os.replace(tmp, path)
    say(f"rendered {len(written)} frame{'s' if len(written) > 1 else ''} into {out_dir} in {time.time() - t0:.1f} s "
        f"({scene.cycles.samples} samples, {scene.render.resolution_x * percent // 100} by "
        f"{scene.render.resolution_y * percent // 100})")


def main(argv):
    parser = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.split("\n")[0])
    parser.add_argument("dir", metavar="DIR", help="a ddmesh run folder")
    parser.add_argument("--render", action="store_true",
                        help="render every written frame with Cycles into DIR/blender/")
    parser.add_argument("--frames", default="",
                        help="with --render: the frames to render, e.g. 0,50,100 (default: all)")
    parser.add_argument("--samples", type=int, default=16, help="Cycles samples a pixel")
    parser.add_argument("--percent", type=int, default=100,
                        help="resolution, percent of the PNG pictures' size")
    args = parser.parse_args(argv)
    if args.samples < 1 or not 1 <= args.percent <= 400:
        fail("--samples must be at least 1, --percent in [1, 400]")
    try:
        chosen = [int(f) for f in args.frames.split(",")] if args.frames else None
    except ValueError:
        fail(f"--frames {args.frames}: not a list of frame numbers such as 0,50,100")
    folder = os.path.abspath(args.dir)
    try:
        run, frames = read_run(folder)
        written = [f for f, _ in frames]
        missing = sorted(set(chosen or []) - set(written))
        if missing:
            raise InputError(f"--frames: frame {missing[0]} is not among the run's written frames")
        scene = import_run(run, frames)
    except InputError as e:
        fail(str(e))
    if chosen is not None:
        written = sorted(set(chosen))
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = args.samples
    scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
    scene.cycles.max_bounces = 4
    scene.view_settings.view_transform = "Standard"  # colors as in ddmesh's pictures
    blend = os.path.join(folder, "scene.blend")
    save_atomic(blend)
    say(f"wrote {blend} in {time.time() - STARTED:.2f} s")
    if args.render:
        render(scene, folder, written, args.percent)


if __name__ == "__main__":
    try:
        main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
    except SystemExit:
        raise
    except BaseException:  # Blender would go on and exit 0
        import traceback
        traceback.print_exc()
        sys.exit(1)
