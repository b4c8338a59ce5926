# Motions written in Python: a velocity field that merges two spheres, registered by name or
# passed to the simulation.
import numpy as np
import pytest

import ddmesh
from conftest import small_cube

LATTICE = 1  # the VertexFlag of air lattice points, which stay


class Converge:
    """Two spheres driven into each other by a velocity field for `frames` frames, then still:
    a point moves with the sphere it lies in (the second sphere first, as it has moved so far),
    else with its own object's."""

    def __init__(self, params):
        self.centers = np.array(params["centers"], dtype=float)
        self.velocities = np.array(params["velocities"], dtype=float)
        self.radius = params["radius"]
        self.frames = params["frames"]

    def __call__(self, frame, index):
        p = frame.points
        if index > self.frames:
            return p
        owner = frame.object.copy()
        center = self.centers[1] + (index - 1) * self.velocities[1]
        owner[np.linalg.norm(p - center, axis=1) < self.radius] = 1
        moving = (owner >= 0) & ((frame.flags & LATTICE) == 0)
        moved = p.copy()
        moved[moving] += self.velocities[owner[moving]]
        return moved


def two_spheres(motion):
    return {
        "name": "two_spheres", "spacing": 0.08, "frames": 8, "seed": 1,
        "domain": {"min": [-1.4, -0.8, -0.8], "max": [1.4, 0.8, 0.8]},
        "objects": [
            {"shape": "sphere", "radius": 0.45, "material": 1,
             "transform": {"translate": [-0.6, 0.1, 0]}},
            {"shape": "sphere", "radius": 0.45, "material": 1,
             "transform": {"translate": [0.6, -0.1, 0]}}],
        "motion": motion,
    }


CONVERGE = {"type": "converge", "centers": [[-0.6, 0.1, 0], [0.6, -0.1, 0]],
            "velocities": [[0.04, 0, 0], [-0.04, 0, 0]], "radius": 0.45, "frames": 5}


def test_a_python_velocity_field_merges_two_spheres_into_one_closed_surface():
    ddmesh.register_motion("converge", Converge)
    assert "converge" in ddmesh.motion_types()
    sim = ddmesh.Simulation(two_spheres(CONVERGE), threads=2)
    components = []

    def measure():
        m = sim.metrics()["materials"]["1"]
        assert m["closed"], f"frame {sim.index}"
        components.append(m["components"])

    measure()
    for _ in sim.run():
        measure()
    assert components[0] == 2 and components[-1] == 1, components
    assert components == sorted(components, reverse=True), components


def test_a_motion_callable_is_called_once_a_frame_with_the_current_frame():
    seen = []

    def shift(frame, index):
        seen.append((frame.index, index, frame is sim.frame))
        moved = frame.points.copy()
        moved[frame.object >= 0] += [0.01, 0, 0]
        return moved

    sim = ddmesh.Simulation(small_cube(), motion=shift)
    before = sim.frame
    after = sim.step()
    assert seen == [(0, 1, True)]
    moved = before.object >= 0
    same = np.isin(after.ids, before.ids[moved])
    assert same.sum() > 0
    np.testing.assert_array_equal(after.previous_positions[same] + [0.01, 0, 0],
                                  after.points[same])


def test_a_motion_may_keep_only_some_points():
    def drop_first_ten(frame, index):
        return frame.points, np.arange(10, len(frame.points))

    sim = ddmesh.Simulation(small_cube(), motion=drop_first_ten)
    gone = sim.frame.ids[:10]
    sim.step()
    assert not np.isin(gone, sim.frame.ids).any()  # ids are never given again


def test_a_motion_that_fails_leaves_the_simulation_as_it_was():
    def bad(kind):
        def motion(frame, index):
            if kind == "raise":
                raise RuntimeError("motion broke")
            if kind == "nan":
                p = frame.points.copy()
                p[3, 1] = np.nan
                return p
            if kind == "shape":
                return frame.points[:, :2]
            return frame.points, np.array([5, 2])
        return motion

    for kind, error, message in [("raise", RuntimeError, "motion broke"),
                                 ("nan", ValueError, "point 3 is not finite"),
                                 ("shape", ValueError, "is not \\(V, 3\\)"),
                                 ("kept", ValueError, "increasing point indices")]:
        sim = ddmesh.Simulation(small_cube(), motion=bad(kind))
        frame = sim.frame
        with pytest.raises(error, match=message):
            sim.step()
        assert sim.index == 0 and sim.frame is frame


def test_a_registered_factory_that_rejects_its_parameters_raises_an_input_error():
    calls = []

    def factory(params):
        if "speed" not in params:
            raise KeyError("speed is required")

        def motion(frame, index):  # the object moves `speed` hundredths along x
            calls.append(index)
            p = frame.points.copy()
            p[(frame.flags & 1) == 0, 0] += 0.01 * params["speed"]
            return p
        return motion

    ddmesh.register_motion("needs_speed", factory)
    with pytest.raises(ddmesh.InputError, match="scene dict: motion: 'speed is required'"):
        ddmesh.Simulation(small_cube(type="needs_speed"))
    sim = ddmesh.Simulation(small_cube(type="needs_speed", speed=3))
    before = dict(zip(sim.frame.ids, sim.frame.points))
    sim.step()
    assert calls == [1]
    # The scene's parameters reached the motion: every object point it kept moved 0.03 in x.
    f = sim.frame
    moved = [p - before[i] for i, p, flags in zip(f.ids, f.points, f.flags)
             if i in before and not flags & 1]
    assert len(moved) > 100
    np.testing.assert_allclose(moved, [[0.03, 0, 0]] * len(moved), atol=1e-12)
