# Shared helpers of the Python tests: small scenes, the command line, and VTU frames read back.
import os
import pathlib
import subprocess

import numpy as np
import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("DDMESH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
DDMESH_EXE = os.environ.get("DDMESH_EXE", str(SOURCE_DIR / "build" / "ddmesh"))


def small_cube(**motion):
    """A unit cube at a coarse spacing (a few thousand cells), rigidly turning by default."""
    return {
        "name": "small_cube", "spacing": 0.12, "domain_margin": 0.3, "frames": 3, "seed": 3,
        "objects": [{"shape": "box", "size": [1, 1, 1], "material": 1}],
        "motion": motion or {"type": "rigid", "rotate_deg_per_frame": [2, 3, 5],
                             "translate_per_frame": [0.01, 0, 0], "center": [0.1, 0, 0]},
    }


def run_cli(scene, out, frames, threads):
    """`ddmesh run SCENE` writing VTU frames into out; returns the frames folder."""
    subprocess.run([DDMESH_EXE, "run", str(scene), "--frames", str(frames), "--threads",
                    str(threads), "--format", "vtu", "--out", str(out), "--quiet"], check=True)
    return pathlib.Path(out) / "frames"


def read_vtu(path):
    """(points, ids, cells, labels) of a ddmesh VTU frame, read with VTK when it is installed
    (python3-vtk9), else with meshio."""
    try:
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    except ImportError:
        import meshio
        m = meshio.read(path)
        return (m.points, m.point_data["id"], m.cells_dict["tetra"], m.cell_data["material"][0])
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    points = vtk_to_numpy(grid.GetPoints().GetData())
    cells = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    return (points, vtk_to_numpy(grid.GetPointData().GetArray("id")), cells,
            vtk_to_numpy(grid.GetCellData().GetArray("material")))


@pytest.fixture
def cube_scene():
    return small_cube()
