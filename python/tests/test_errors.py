# Bad input raises, with the command line's messages for scenes, and leaves the simulation as
# it was.
import json
import subprocess

import numpy as np
import pytest

import ddmesh
from conftest import DDMESH_EXE, small_cube


def cli_message(scene_file):
    """What `ddmesh run` says about a scene file, without its "ddmesh: error: " prefix."""
    r = subprocess.run([DDMESH_EXE, "run", str(scene_file), "--frames", "0", "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    return r.stderr.strip().removeprefix("ddmesh: error: ")


def test_input_error_is_a_value_error():
    assert issubclass(ddmesh.InputError, ValueError)


@pytest.mark.parametrize("change", [
    lambda s: s.update(spacing=-1),
    lambda s: s.update(colour=1),
    lambda s: s["objects"][0].update(shape="blob"),
    lambda s: s["motion"].update(type="nope"),
    lambda s: s["motion"].update(jitter=3),
])
def test_a_bad_scene_file_gives_the_clis_message(tmp_path, change):
    scene = small_cube()
    change(scene)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(scene))
    with pytest.raises(ddmesh.InputError) as e:
        ddmesh.Simulation(path)
    assert str(e.value) == cli_message(path)
    # The same scene as a dict or JSON text: the same message, from another origin.
    for given, origin in [(scene, "scene dict"), (json.dumps(scene), "scene JSON")]:
        with pytest.raises(ddmesh.InputError) as e:
            ddmesh.Simulation(given)
        assert str(e.value) == cli_message(path).replace(str(path), origin, 1)


def test_unknown_scene_names_files_and_bad_json(tmp_path):
    with pytest.raises(ddmesh.InputError, match="no such scene file or built-in scene"):
        ddmesh.Simulation("no_such_scene")
    (tmp_path / "empty.json").write_text(" ")
    with pytest.raises(ddmesh.InputError, match="the scene file is empty"):
        ddmesh.Simulation(tmp_path / "empty.json")
    with pytest.raises(ddmesh.InputError, match="scene JSON: not valid JSON"):
        ddmesh.Simulation("{not json")
    with pytest.raises(TypeError):
        ddmesh.Simulation(42)


def test_bad_settings():
    with pytest.raises(ddmesh.InputError, match="threads must be from 1 to 1024, got 0"):
        ddmesh.Simulation(small_cube(), threads=0)
    # Beyond the command line's limit: refused before OpenMP tries a team that large.
    with pytest.raises(ddmesh.InputError, match="threads must be from 1 to 1024, got 1000000"):
        ddmesh.Simulation(small_cube(), threads=10**6)
    for density in (-1, float("nan"), float("inf")):
        with pytest.raises(ddmesh.InputError, match="the grid density must be 0 .* or a positive"):
            ddmesh.Simulation(small_cube(), grid_density=density)
    for wrong in (dict(threads="2"), dict(threads=1.5), dict(locator=3), dict(grid_density="a")):
        with pytest.raises(TypeError):
            ddmesh.Simulation(small_cube(), **wrong)
    for scene in (None, [], 42):
        with pytest.raises(TypeError):
            ddmesh.Simulation(scene)
    with pytest.raises(ddmesh.InputError, match="unknown locator 'fast'"):
        ddmesh.Simulation(small_cube(), locator="fast")
    with pytest.raises(TypeError, match="motion must be callable"):
        ddmesh.Simulation(small_cube(), motion=3)


def snapshot(sim):
    f = sim.frame
    return sim.index, f.points.copy(), f.ids.copy(), f.cells.copy(), f.labels.copy()


def assert_unchanged(sim, before):
    after = snapshot(sim)
    assert after[0] == before[0]
    for a, b in zip(after[1:], before[1:]):
        np.testing.assert_array_equal(a, b)


def test_bad_positions_raise_value_errors_and_leave_the_simulation_as_it_was():
    sim = ddmesh.Simulation(small_cube())
    sim.step()
    p = sim.frame.points
    V = len(p)
    nan, inf = p.copy(), p.copy()
    nan[7, 2] = np.nan
    inf[V - 1, 0] = -np.inf
    cases = [
        (p[:-1], f"positions: {V - 1} points given, the frame has {V}"),
        (np.vstack([p, p[:1]]), f"positions: {V + 1} points given, the frame has {V}"),
        (p[:, :2], rf"positions: shape \({V}, 2\) is not \(V, 3\) with V = {V}"),
        (p.reshape(-1), rf"positions: shape \({3 * V},\) is not \(V, 3\)"),
        (p.astype(str), "positions: dtype <U.* is not a real number type"),
        (p.astype(complex), "positions: dtype complex128 is not a real number type"),
        (p > 0, "positions: dtype bool is not a real number type"),
        ([[1, 2]], r"positions: shape \(1, 2\)"),
        ("abc", "positions: dtype <U3 is not a real number type"),
        (nan, "positions: point 7 is not finite"),
        (inf, f"positions: point {V - 1} is not finite"),
    ]
    before = snapshot(sim)
    metrics = sim.metrics()
    for positions, message in cases:
        with pytest.raises(ValueError, match=message):
            sim.step(positions)
        assert_unchanged(sim, before)
        assert sim.metrics() == metrics
    # Still steps, from where it was; float32 positions are converted.
    sim.step(np.asarray(p, dtype=np.float32))
    assert sim.index == 2


def test_bad_write_and_run_options(tmp_path):
    sim = ddmesh.Simulation(small_cube())
    with pytest.raises(ddmesh.InputError, match="unknown format 'stl'"):
        sim.write(tmp_path, ["stl"])
    with pytest.raises(ddmesh.InputError, match="every must be at least 1"):
        sim.run(frames=2, every=0)
    assert sim.index == 0


@pytest.mark.parametrize("arguments, error, message", [
    (dict(frames=-1), ddmesh.InputError, "frames must be at least 0, got -1"),
    (dict(every=0), ddmesh.InputError, "every must be at least 1, got 0"),
    (dict(checkpoint_every=-2), ddmesh.InputError, "checkpoint_every must be at least 0, got -2"),
    (dict(formats=["stl"]), ddmesh.InputError, "unknown format 'stl' .known: ply, obj"),
    (dict(frames="a"), TypeError, ""),
    (dict(formats="ply"), TypeError, ""),  # a list of names, not one string
    (dict(formats=[None]), TypeError, ""),
    (dict(out=3), TypeError, ""),
])
def test_every_argument_of_run_is_checked_before_a_frame_is_stepped(tmp_path, arguments, error,
                                                                   message):
    sim = ddmesh.Simulation(small_cube())
    before = snapshot(sim)
    with pytest.raises(error, match=message):
        list(sim.run(out=arguments.pop("out", tmp_path / "out"), **arguments))
    assert_unchanged(sim, before)
    assert not (tmp_path / "out").exists()  # nothing written
    # The module's run takes the same settings, and checks them before it makes a folder.
    if error is ddmesh.InputError:
        with pytest.raises(error, match=message):
            ddmesh.run(small_cube(), out=tmp_path / "module", progress=False, **arguments)
        assert not (tmp_path / "module").exists()


def test_bad_arguments_of_write_resume_and_the_modules_run(tmp_path):
    sim = ddmesh.Simulation(small_cube())
    before = snapshot(sim)
    (tmp_path / "a_file").write_text("x")
    with pytest.raises(ddmesh.InputError, match="a_file: exists and is not a folder"):
        sim.write(tmp_path / "a_file")
    for wrong in (dict(dir=None), dict(dir=tmp_path / "w", formats="ply"),
                  dict(dir=tmp_path / "w", formats=[1])):
        with pytest.raises(TypeError):
            sim.write(**wrong)
    assert_unchanged(sim, before)
    # Simulation.resume: a folder without a run, then a good run folder with a bad thread count.
    with pytest.raises(ddmesh.InputError, match="holds no ddmesh run to resume"):
        ddmesh.Simulation.resume(tmp_path / "nothing")
    with pytest.raises(TypeError):
        ddmesh.Simulation.resume(3)
    out = ddmesh.run(small_cube(), out=tmp_path / "run", frames=1, checkpoint_every=1,
                     progress=False)
    with pytest.raises(ddmesh.InputError, match="threads must be from 1 to 1024, got 0"):
        ddmesh.Simulation.resume(out, threads=0)
    assert ddmesh.Simulation.resume(out).index == 1
    # ddmesh.run: its settings as the command line's.
    with pytest.raises(ddmesh.InputError, match="threads must be from 1 to 1024, got 0"):
        ddmesh.run(small_cube(), out=tmp_path / "r1", threads=0, progress=False)
    with pytest.raises(ddmesh.InputError, match="unknown locator 'x'"):
        ddmesh.run(small_cube(), out=tmp_path / "r2", locator="x", progress=False)
    with pytest.raises(ddmesh.InputError, match="r3: holds no ddmesh run to resume"):
        ddmesh.run(small_cube(), out=tmp_path / "r3", resume=True, progress=False)
    with pytest.raises(TypeError):
        ddmesh.run(3, out=tmp_path / "r4", progress=False)
    assert not any((tmp_path / r).exists() for r in ("r1", "r2", "r4"))


def test_register_motion_refuses_a_bad_name_or_factory():
    with pytest.raises(ddmesh.InputError, match="'' is not a motion type name"):
        ddmesh.register_motion("", lambda d: None)
    with pytest.raises(ddmesh.InputError, match="'my motion' is not a motion type name"):
        ddmesh.register_motion("my motion", lambda d: None)
    # A built-in motion is not replaced: scenes that name it keep it.
    with pytest.raises(ddmesh.InputError, match="'rigid' is a built-in motion type"):
        ddmesh.register_motion("rigid", lambda d: None)
    with pytest.raises(TypeError, match="the factory must be callable"):
        ddmesh.register_motion("still_here", 3)
    with pytest.raises(TypeError):
        ddmesh.register_motion(3, lambda d: None)
    assert "still_here" not in ddmesh.motion_types()
    sim = ddmesh.Simulation(small_cube())
    sim.step()  # rigid, as built in
    assert sim.index == 1
