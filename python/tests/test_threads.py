# The GIL is released while the C++ stages run, and Ctrl-C stops a run between frames.
import os
import signal
import threading

import pytest

import ddmesh
from conftest import small_cube


def finer_cube():
    # About 60 000 cells, 0.1 s a frame, turning slowly enough for its spacing (at most 0.75
    # of the air lattice's 0.09 a frame).
    return dict(small_cube(type="rigid", rotate_deg_per_frame=[1, 1, 2]), spacing=0.03)


def test_other_python_threads_run_while_a_frame_is_made():
    # This thread sees a step in progress ("a step is running") only if it runs while the
    # other thread is inside a step's C++ stages (a built-in motion: no Python is called there).
    # With the GIL held from a step's start to its end, it could only run between steps, and
    # would never see one running.
    sim = ddmesh.Simulation(finer_cube())
    stepper = threading.Thread(target=lambda: [sim.step() for _ in range(5)])
    seen_running = 0
    stepper.start()
    while stepper.is_alive():
        try:
            sim.frame
        except RuntimeError as e:
            assert "a step is running" in str(e)
            seen_running += 1
    stepper.join()
    assert sim.index == 5
    assert seen_running > 0


def test_reading_or_stepping_during_another_threads_step_raises():
    # The step is held inside its motion (Event.wait releases the GIL) until this thread has
    # tried: no timing involved.
    started, tried = threading.Event(), threading.Event()

    def held(frame, index):
        started.set()
        assert tried.wait(timeout=60)
        return frame.points

    sim = ddmesh.Simulation(small_cube(), motion=held)
    stepper = threading.Thread(target=sim.step)
    stepper.start()
    assert started.wait(timeout=60)
    try:
        with pytest.raises(RuntimeError, match="a step is running"):
            sim.frame
        with pytest.raises(RuntimeError, match="a step is running"):
            sim.step()
    finally:
        tried.set()
        stepper.join()
    assert sim.frame.index == 1

    def steps_again(frame, index):
        return sim.step()

    sim = ddmesh.Simulation(finer_cube(), motion=steps_again)
    with pytest.raises(RuntimeError, match="a step is running"):
        sim.step()
    assert sim.index == 0


def test_ctrl_c_stops_a_run_between_frames():
    sim = ddmesh.Simulation(finer_cube())
    yielded = []
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        for frame in sim.run(frames=100):
            yielded.append(frame.index)
    timer.join()
    assert sim.index < 100 and sim.frame.index == sim.index  # a whole frame, not half of one
    sim.step()  # and it goes on from there
