# A simulation stepped from Python gives the command line's frames, and its arrays are copies.
import json
import subprocess

import numpy as np
import pytest

import ddmesh
from conftest import DDMESH_EXE, SOURCE_DIR, read_vtu, run_cli, small_cube


@pytest.mark.parametrize("threads", [1, 2])
def test_a_built_in_scene_gives_the_arrays_of_the_cli_vtu_frames(tmp_path, threads):
    frames = 2
    vtu = run_cli("sphere", tmp_path / "run", frames, threads)
    sim = ddmesh.Simulation("sphere", threads=threads)
    for k in range(frames + 1):
        frame = sim.frame if k == 0 else sim.step()
        points, ids, cells, labels = read_vtu(vtu / f"frame_{k:05d}.vtu")
        assert frame.index == k
        np.testing.assert_array_equal(frame.ids, ids)
        np.testing.assert_array_equal(frame.cells, cells)
        np.testing.assert_array_equal(frame.labels, labels)
        np.testing.assert_array_equal(frame.points, points)


def rigid_positions(frame, index, scene):
    """The built-in rigid motion's positions (motion/rigid.cpp, no jitter), with its arithmetic
    in its order, so that they come out bit for bit."""
    from math import cos, pi, sin
    m = scene["motion"]
    t = np.array(m["translate_per_frame"], dtype=float)
    c = np.array(m["center"], dtype=float) + float(index - 1) * t
    rx, ry, rz = (d * pi / 180 for d in m["rotate_deg_per_frame"])
    p = frame.points.copy()
    moves = ((frame.flags & 1) == 0) & (frame.object >= 0)
    x, y, z = (p[moves, i] - c[i] for i in range(3))
    x, y, z = x, cos(rx) * y - sin(rx) * z, sin(rx) * y + cos(rx) * z
    x, y, z = cos(ry) * x + sin(ry) * z, y, -sin(ry) * x + cos(ry) * z
    x, y, z = cos(rz) * x - sin(rz) * y, sin(rz) * x + cos(rz) * y, z
    for i, v in enumerate((x, y, z)):
        p[moves, i] = v + c[i] + t[i]
    return p


def test_step_with_the_rigid_motions_positions_gives_the_built_in_motions_frames():
    scene = small_cube()
    built_in = ddmesh.Simulation(scene, threads=2)
    given = ddmesh.Simulation(json.dumps(scene), threads=2)
    for index in range(1, 4):
        positions = rigid_positions(given.frame, index, scene)
        a, b = built_in.step(), given.step(positions)
        for name in ("points", "ids", "object", "flags", "previous_positions", "cells",
                     "neighbors", "labels"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
        assert built_in.metrics()["materials"] == given.metrics()["materials"]


def test_frame_arrays_are_read_only_copies_that_stay_valid_after_further_steps():
    sim = ddmesh.Simulation(small_cube())
    frame0 = sim.frame
    kept = {n: getattr(frame0, n).copy() for n in ("points", "ids", "cells", "labels")}
    assert sim.frame is frame0  # one copy per frame
    with pytest.raises(ValueError):
        frame0.points[0, 0] = 1.0
    sim.step()
    sim.step()
    assert sim.frame is not frame0 and sim.frame.index == 2
    for name, values in kept.items():
        np.testing.assert_array_equal(getattr(frame0, name), values)
    assert not np.array_equal(sim.frame.points, frame0.points)


def test_frame_shapes_and_dtypes():
    f = ddmesh.Simulation(small_cube()).frame
    V, C = len(f.points), len(f.cells)
    expected = {"points": ((V, 3), np.float64), "ids": ((V,), np.uint64),
                "object": ((V,), np.int32), "flags": ((V,), np.uint8),
                "durability": ((V,), np.float32), "previous_positions": ((V, 3), np.float64),
                "cells": ((C, 4), np.uint32), "neighbors": ((C, 4), np.int32),
                "labels": ((C,), np.int32)}
    for name, (shape, dtype) in expected.items():
        a = getattr(f, name)
        assert a.shape == shape and a.dtype == dtype, name
    np.testing.assert_array_equal(f.previous_positions, f.points)  # frame 0: itself


def test_surfaces_metrics_and_surface_mesh_agree():
    sim = ddmesh.Simulation(small_cube())
    sim.step()
    m = sim.metrics()
    assert m["frame"] == 1 and m["cells"] == len(sim.frame.cells)
    (s,) = sim.surfaces()
    assert s["material"] == 1 and m["materials"]["1"]["faces"] == len(s["faces"])
    np.testing.assert_array_equal(s["vertices"], sim.frame.points[s["point_indices"]])
    np.testing.assert_array_equal(s["point_ids"], sim.frame.ids[s["point_indices"]])
    V, F, material = sim.surface_mesh()
    assert len(F) == len(s["faces"]) and (material == 1).all() and F.max() < len(V)


def test_run_yields_every_kth_frame_and_the_last_and_writes_them(tmp_path):
    sim = ddmesh.Simulation(small_cube())
    indices = [f.index for f in sim.run(frames=5, every=2, out=tmp_path, formats=["ply", "vtu"])]
    assert indices == [2, 4, 5] and sim.index == 5
    written = sorted(p.name for p in (tmp_path / "frames").iterdir())
    assert written == [f"frame_{k:05d}.{e}" for k in (0, 2, 4, 5) for e in ("ply", "vtu")]
    assert (tmp_path / "series.pvd").read_text().count("<DataSet") == 4
    assert [f.index for f in sim.run()] == []  # the scene's 3 frames are done


def test_to_meshio_has_the_vtu_arrays(tmp_path):
    meshio = pytest.importorskip("meshio")
    sim = ddmesh.Simulation(small_cube())
    sim.step()
    mesh = sim.frame.to_meshio()
    np.testing.assert_array_equal(mesh.cells_dict["tetra"], sim.frame.cells)
    np.testing.assert_array_equal(mesh.cell_data["material"][0], sim.frame.labels)
    np.testing.assert_array_equal(mesh.point_data["id"], sim.frame.ids)
    meshio.write(tmp_path / "f.vtu", mesh)
    assert len(meshio.read(tmp_path / "f.vtu").points) == len(sim.frame.points)


def test_the_version_is_the_command_lines():
    """ddmesh.__version__ is what `ddmesh --version` prints after "ddmesh ", with the commit
    when the source is a git checkout."""
    r = subprocess.run([DDMESH_EXE, "--version"], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "ddmesh " + ddmesh.__version__
    assert ddmesh.__version__.split(" ")[0].count(".") == 2
    if (SOURCE_DIR / ".git").exists():
        assert " (commit " in ddmesh.__version__


def test_step_to_positions_keeps_the_air_lattice():
    """Positions given for the air lattice's points are not taken: the README's shift of every
    point moves the objects only, and the lattice neither moves nor doubles."""
    scene = small_cube()
    scene["air"] = "uniform"
    sim = ddmesh.Simulation(scene)
    before = sim.frame
    lattice = (before.flags & 1) != 0
    sim.step(before.points + [0.01, 0, 0])
    after = sim.frame
    kept = (after.flags & 1) != 0
    assert kept.sum() == lattice.sum()
    assert np.array_equal(np.sort(after.points[kept], axis=0), np.sort(before.points[lattice], axis=0))
    was = {int(i): p for i, p, o in zip(before.ids, before.points, before.object) if o >= 0}
    moved = [p - was[int(i)] for i, p in zip(after.ids, after.points) if int(i) in was]
    assert len(moved) > 0.9 * len(was) and np.allclose(moved, [0.01, 0, 0])  # the objects moved
