# ddmesh's PLY frames read by the readers Debian packages: meshio, VTK's vtkPLYReader,
# Blender's importer and CGAL's reader (through `ddmesh check`), each with the same counts.
import json
import shutil
import struct
import subprocess

import numpy as np
import pytest

from conftest import DDMESH_EXE


@pytest.fixture(scope="module")
def frame(tmp_path_factory):
    """A frame of two spheres of two materials that overlap: a PLY with points of both."""
    d = tmp_path_factory.mktemp("ply_readers")
    scene = {
        "name": "overlap", "spacing": 0.1, "frames": 8, "domain_margin": 0.4,
        "objects": [
            {"shape": "sphere", "radius": 0.5, "material": 1, "color": [1, 0.5, 0],
             "transform": {"translate": [-0.6, 0, 0]}},
            {"shape": "sphere", "radius": 0.5, "material": 2, "color": [0, 0.5, 1],
             "transform": {"translate": [0.6, 0, 0]}}],
        "motion": {"type": "collision", "velocities": [[0.03, 0, 0], [-0.03, 0, 0]]}}
    (d / "scene.json").write_text(json.dumps(scene))
    subprocess.run([DDMESH_EXE, "run", str(d / "scene.json"), "--out", str(d / "out"),
                    "--quiet"], check=True)
    return d / "out" / "frames" / "frame_00008.ply"


def header_counts(path):
    counts = {}
    with open(path, "rb") as f:
        for line in f:
            words = line.split()
            if words[0] == b"end_header":
                return counts
            if words[0] == b"element":
                counts[words[1].decode()] = int(words[2])


def vertex_record(path):
    """The vertex properties of the PLY's header: {name: (offset, struct code)}, the record's size."""
    codes = {b"float": "f", b"uchar": "B", b"int": "i", b"uint": "I"}
    fields, size, in_vertex = {}, 0, False
    with open(path, "rb") as f:
        for line in f:
            words = line.split()
            if words[0] == b"end_header":
                return fields, size
            if words[0] == b"element":
                in_vertex = words[1] == b"vertex"
            elif words[0] == b"property" and in_vertex:
                fields[words[2].decode()] = (size, codes[words[1]])
                size += struct.calcsize(codes[words[1]])


def vertex_column(path, name):
    data = path.read_bytes()
    body = data.index(b"end_header\n") + 11
    n = header_counts(path)["vertex"]
    fields, size = vertex_record(path)
    offset, code = fields[name]
    return np.array([struct.unpack_from("<" + code, data, body + size * v + offset)[0]
                     for v in range(n)])


def vertex_materials(path):
    return vertex_column(path, "material")


def test_meshio_reads_the_frame_with_its_materials(frame):
    meshio = pytest.importorskip("meshio")
    counts = header_counts(frame)
    mesh = meshio.read(frame)
    assert len(mesh.points) == counts["vertex"]
    assert [c.type for c in mesh.cells] == ["triangle"]
    triangles = mesh.cells[0].data
    assert len(triangles) == counts["face"]
    material = mesh.point_data["material"]
    assert set(material) == {1, 2}
    assert (material == vertex_materials(frame)).all()
    # A face's material is that of its vertices: all three agree.
    m = material[triangles]
    assert (m == m[:, :1]).all()


def test_the_frame_carries_ids_velocities_and_normals(frame):
    """Each vertex: its point's id (the same point, the same id, in the frame before), its
    velocity, the displacement since that frame times the frame rate (24 a second), and its
    unit normal, on the side its faces face."""
    meshio = pytest.importorskip("meshio")
    mesh, before = meshio.read(frame), meshio.read(frame.parent / "frame_00007.ply")
    d = mesh.point_data
    assert {"nx", "ny", "nz", "id", "vx", "vy", "vz"} <= set(d)
    assert (d["id"] == vertex_column(frame, "id")).all()
    where = {int(i): p for i, p in zip(before.point_data["id"], before.points)}
    velocity = np.stack([d["vx"], d["vy"], d["vz"]], axis=1)
    old = [k for k, i in enumerate(d["id"]) if int(i) in where]
    assert len(old) > 0.9 * len(mesh.points)  # most points were there in frame 7
    moved = mesh.points[old] - np.array([where[int(i)] for i in d["id"][old]])
    assert np.abs(moved).max() > 0.01  # the spheres move 0.03 a frame
    assert np.allclose(velocity[old], 24 * moved, atol=1e-4)
    normal = np.stack([d["nx"], d["ny"], d["nz"]], axis=1)
    assert np.allclose(np.linalg.norm(normal, axis=1), 1, atol=1e-5)
    t = mesh.cells[0].data
    p = mesh.points
    face = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    assert (np.einsum("ij,ij->i", face, normal[t].sum(axis=1)) > 0).mean() > 0.99


def test_vtk_reads_the_frame_with_its_colors(frame):
    pytest.importorskip("vtkmodules")
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOPLY import vtkPLYReader
    counts = header_counts(frame)
    reader = vtkPLYReader()
    reader.SetFileName(str(frame))
    reader.Update()
    polydata = reader.GetOutput()
    assert polydata.GetNumberOfPoints() == counts["vertex"]
    assert polydata.GetNumberOfCells() == counts["face"]
    assert polydata.GetPointData().GetNormals().GetNumberOfTuples() == counts["vertex"]
    rgb = vtk_to_numpy(polydata.GetPointData().GetArray("RGB"))
    assert (rgb == [255, 0, 255]).all(axis=1).any()  # the points the spheres share, magenta


def test_blenders_importer_reads_the_frame(frame, tmp_path):
    if shutil.which("blender") is None:
        pytest.skip("Blender is not installed (scripts/setup.sh --blender)")
    out = tmp_path / "counts.json"
    script = (
        "import bpy, json\n"
        f"bpy.ops.import_mesh.ply(filepath={str(frame)!r})\n"
        "me = bpy.context.selected_objects[0].data\n"
        f"json.dump([len(me.vertices), len(me.polygons), [a.name for a in me.color_attributes]],"
        f" open({str(out)!r}, 'w'))\n")
    subprocess.run(["blender", "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1",
                    "--python-expr", script], check=True, capture_output=True)
    counts = header_counts(frame)
    assert json.loads(out.read_text()) == [counts["vertex"], counts["face"], ["Col"]]


def test_cgals_reader_reads_the_frame(frame):
    result = subprocess.run([DDMESH_EXE, "check", str(frame)], capture_output=True, text=True)
    counts = header_counts(frame)
    assert f"vertices {counts['vertex']}, faces {counts['face']}" in result.stdout, result.stdout
