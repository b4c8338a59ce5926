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
                    "--quiet", "--every", "8"], check=True)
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


def vertex_materials(path):
    data = path.read_bytes()
    body = data.index(b"end_header\n") + 11
    n = header_counts(path)["vertex"]
    return np.array([struct.unpack_from("<i", data, body + 19 * v + 15)[0] for v in range(n)])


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
