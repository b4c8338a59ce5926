# A Python run makes the run folder `ddmesh run` makes (run.json, metrics.jsonl, frames,
# checkpoints), refuses a previous run's folder, and resumes from it as the command line does.
import json
import subprocess

import numpy as np
import pytest

import ddmesh
from conftest import DDMESH_EXE, small_cube


def frames_of(folder):
    return {p.name: p.read_bytes() for p in sorted((folder / "frames").iterdir())}


def metrics_of(folder):
    return [json.loads(line) for line in (folder / "metrics.jsonl").read_text().splitlines()]


def cli(*args):
    return subprocess.run([DDMESH_EXE, *map(str, args)], capture_output=True, text=True)


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "small_cube.json"
    path.write_text(json.dumps(small_cube()))
    return path


def test_a_python_run_folder_is_the_command_lines(scene_file, tmp_path):
    """Simulation.run(out=...) for 2 frames, then `ddmesh run --resume --frames 4`: the same
    frames, byte for byte, as `ddmesh run --frames 4`."""
    assert cli("run", scene_file, "--frames", 4, "--checkpoint-every", 2, "--out",
               tmp_path / "cli", "--quiet").returncode == 0
    sim = ddmesh.Simulation(str(scene_file))
    assert sim.metrics()["identity_drift"] == 0.0  # frame 0's metrics, as the command line's
    out = tmp_path / "py"
    assert len(list(sim.run(frames=2, out=out, checkpoint_every=2))) == 2
    run = json.loads((out / "run.json").read_text())
    assert run["status"] == "complete" and run["settings"]["frames"] == 2
    assert "not_resumable" not in run
    assert [m["frame"] for m in metrics_of(out)] == [0, 1, 2]
    assert "identity_drift" in metrics_of(out)[0]
    resumed = cli("run", scene_file, "--resume", "--frames", 4, "--out", out, "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads((out / "run.json").read_text())["resumed_from_frame"] == 2
    assert frames_of(out) == frames_of(tmp_path / "cli")
    assert [m["frame"] for m in metrics_of(out)] == [0, 1, 2, 3, 4]


def test_a_folder_holding_a_run_is_refused_unless_forced(scene_file, tmp_path):
    out = tmp_path / "out"
    list(ddmesh.Simulation(str(scene_file)).run(frames=1, out=out))
    with pytest.raises(ddmesh.InputError, match="holds a previous ddmesh run"):
        list(ddmesh.Simulation(str(scene_file)).run(frames=1, out=out))
    with pytest.raises(ddmesh.InputError, match="holds a previous ddmesh run"):
        ddmesh.Simulation(str(scene_file)).write(out)
    list(ddmesh.Simulation(str(scene_file)).run(frames=2, out=out, force=True))
    assert [m["frame"] for m in metrics_of(out)] == [0, 1, 2]


def test_write_makes_a_run_folder_that_the_viewers_take(scene_file, tmp_path):
    sim = ddmesh.Simulation(str(scene_file))
    out = tmp_path / "written"
    sim.write(out, ["ply", "png"])
    sim.step()
    sim.step()
    sim.write(out, ["ply", "png"])
    sim.write(out, ["ply", "png"])  # the same frame again: written once
    assert sorted(frames_of(out)) == ["frame_00000.ply", "frame_00002.ply"]
    assert [m["frame"] for m in metrics_of(out)] == [0, 2]
    with pytest.raises(ddmesh.InputError, match="other formats"):
        sim.write(out, ["obj"])
    movie = cli("movie", out)
    assert movie.returncode == 0, movie.stderr
    assert (out / "contact_sheet.png").exists()
    refused = cli("run", scene_file, "--resume", "--out", out)
    assert refused.returncode == 2
    assert "no checkpoint to resume from" in refused.stderr


def test_a_run_of_a_python_motion_is_not_resumed(scene_file, tmp_path):
    """Its frames came from a function the folder does not hold: --resume says so."""
    sim = ddmesh.Simulation(str(scene_file), motion=lambda frame, index: frame.points * 1.001)
    out = tmp_path / "out"
    list(sim.run(frames=2, out=out))
    assert "Python function" in json.loads((out / "run.json").read_text())["not_resumable"]
    refused = cli("run", scene_file, "--resume", "--frames", 3, "--out", out)
    assert refused.returncode == 2
    assert "its motion was a Python function, not its scene's: it cannot be resumed" in refused.stderr
    with pytest.raises(ddmesh.InputError, match="Python function"):
        ddmesh.Simulation.resume(out)


def test_simulation_resume_goes_on_as_an_uninterrupted_run(scene_file, tmp_path):
    out = tmp_path / "out"
    list(ddmesh.Simulation(str(scene_file)).run(frames=2, out=out, checkpoint_every=2))
    resumed = ddmesh.Simulation.resume(out, threads=2)
    assert resumed.index == 2
    whole = ddmesh.Simulation(str(scene_file))
    for _ in range(2):
        whole.step()
    for _ in range(2):
        whole.step()
        resumed.step()
    a, b = whole.frame, resumed.frame
    for name in ("points", "ids", "flags", "cells", "labels"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    with pytest.raises(ddmesh.InputError, match="holds no ddmesh run to resume"):
        ddmesh.Simulation.resume(tmp_path / "nothing")


def test_ddmesh_run_resumes_with_the_runs_settings(scene_file, tmp_path):
    whole = ddmesh.run(str(scene_file), out=tmp_path / "whole", frames=4, every=2,
                       checkpoint_every=2, progress=False)
    part = ddmesh.run(str(scene_file), out=tmp_path / "part", frames=2, every=2,
                      checkpoint_every=2, progress=False)
    with pytest.raises(ddmesh.InputError, match="made with --locator region, not cgal"):
        ddmesh.run(str(scene_file), out=part, frames=4, locator="cgal", resume=True)
    assert ddmesh.run(str(scene_file), out=part, frames=4, resume=True, progress=False) == part
    assert frames_of(part) == frames_of(whole)
    assert sorted(frames_of(part)) == ["frame_00000.ply", "frame_00002.ply", "frame_00004.ply"]


def test_ddmesh_run_takes_a_registered_python_motion(tmp_path):
    class Shift:
        def __init__(self, params):
            self.step = np.array(params["step"], dtype=float)

        def __call__(self, frame, index):
            moved = frame.points.copy()
            moved[frame.object >= 0] += self.step
            return moved

    ddmesh.register_motion("test_shift", Shift)
    scene = small_cube(type="test_shift", step=[0.01, 0, 0])
    out = ddmesh.run(scene, out=tmp_path / "out", frames=3, progress=False)
    m = metrics_of(out)
    assert [r["frame"] for r in m] == [0, 1, 2, 3]
    assert m[-1]["materials"]["1"]["volume"] == pytest.approx(m[0]["materials"]["1"]["volume"],
                                                              rel=1e-2)
    meshio = pytest.importorskip("meshio")
    first, last = (meshio.read(out / "frames" / f"frame_0000{k}.ply").points for k in (1, 3))
    assert last[:, 0].min() - first[:, 0].min() == pytest.approx(0.02, abs=1e-4)  # 2 frames


def test_write_takes_the_vdb_format(scene_file, tmp_path):
    sim = ddmesh.Simulation(str(scene_file))
    try:
        sim.write(tmp_path / "vdb", ["vdb"])
    except ddmesh.InputError as e:
        assert "apt-get install libopenvdb-dev" in str(e)
        pytest.skip("ddmesh was built without OpenVDB")
    data = (tmp_path / "vdb" / "frames" / "frame_00000.vdb").read_bytes()
    assert data[:4] == b" BDV"  # OpenVDB's magic number, 0x56444220, little-endian


def test_pyopenvdb_reads_the_vdb_frames_level_set_back_on_the_ply_surface(scene_file, tmp_path):
    """A written frame's VDB, read with OpenVDB's own Python module (python3-openvdb): one
    FloatGrid a material, named material_N, a level set of voxel size h/2 whose trilinear
    value at every vertex of the frame's PLY surface is within 0.5 h of zero."""
    vdb = pytest.importorskip("pyopenvdb")
    meshio = pytest.importorskip("meshio")
    sim = ddmesh.Simulation(str(scene_file))
    sim.step()
    try:
        sim.write(tmp_path / "out", ["ply", "vdb"])
    except ddmesh.InputError as e:
        assert "apt-get install libopenvdb-dev" in str(e)
        pytest.skip("ddmesh was built without OpenVDB")
    h = small_cube()["spacing"]
    grids, _ = vdb.readAll(str(tmp_path / "out" / "frames" / "frame_00001.vdb"))
    assert [g.name for g in grids] == ["material_1"]
    grid = grids[0]
    assert isinstance(grid, vdb.FloatGrid)
    assert grid.gridClass == vdb.GridClass.LEVEL_SET
    assert grid.transform.voxelSize()[0] == pytest.approx(h / 2)
    lo, hi = grid.evalActiveVoxelBoundingBox()
    dense = np.full(np.array(hi) - np.array(lo) + 2, grid.background, dtype=np.float32)
    grid.copyToArray(dense, ijk=lo)
    surface = meshio.read(tmp_path / "out" / "frames" / "frame_00001.ply").points
    assert len(surface) > 100
    values = []
    for p in surface:  # trilinear, between the voxel centres (OpenVDB's integer coordinates)
        x = np.array(grid.transform.worldToIndex(tuple(float(c) for c in p))) - np.array(lo)
        i = np.floor(x).astype(int)
        t = x - i
        corner = dense[i[0]:i[0] + 2, i[1]:i[1] + 2, i[2]:i[2] + 2]
        w = [np.array([1 - t[a], t[a]]) for a in range(3)]
        values.append(np.einsum("ijk,i,j,k", corner, *w))
    largest = np.max(np.abs(values))  # 0.24 h here, at the cube's corners
    assert largest < 0.5 * h, f"{largest / h:.2f} h"
    # Inside the cube (its centre, 0.5 from its faces, beyond the band) the grid is negative.
    centre = grid.transform.worldToIndex(tuple(float(c) for c in surface.mean(axis=0)))
    assert grid.getConstAccessor().getValue(tuple(int(round(c)) for c in centre)) < 0
