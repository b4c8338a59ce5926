# What a motion written in Python costs: step() on the same scene with the built-in rigid
# motion and with the same rotation written in numpy, median seconds a frame.
#
#   PYTHONPATH=build/python /usr/bin/python3 examples/python/bench_motion.py [SPACING] [FRAMES] [THREADS]
#
# The default spacing 0.02 gives the torus about 1 M cells.
import statistics
import sys
import time

import numpy as np

import ddmesh

spacing = float(sys.argv[1]) if len(sys.argv) > 1 else 0.02
frames = int(sys.argv[2]) if len(sys.argv) > 2 else 5
threads = int(sys.argv[3]) if len(sys.argv) > 3 else 2
DEGREES = 2.0  # a frame, about z
scene = {
    "name": "torus_bench", "spacing": spacing, "domain_margin": 0.4, "seed": 1,
    "objects": [{"shape": "torus", "major_radius": 1.0, "minor_radius": 0.35, "material": 1}],
    "motion": {"type": "rigid", "rotate_deg_per_frame": [0, 0, DEGREES]},
}


def rotate(frame, index):
    """The rigid motion's rotation about z, vectorised: object points turn, the lattice stays."""
    a = np.radians(DEGREES)
    r = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    moving = ((frame.flags & 1) == 0) & (frame.object >= 0)
    p = frame.points.copy()
    p[moving] = p[moving] @ r.T
    return p


def bench(sims):
    """Steps the simulations in turn, `frames` times, the first one first every other frame;
    per simulation the medians of step()'s wall seconds, of its stages' seconds and of the
    motion stage's."""
    wall, stages, in_motion = ([[] for _ in sims] for _ in range(3))
    for i in range(frames):
        for k in range(len(sims)) if i % 2 == 0 else reversed(range(len(sims))):
            sim = sims[k]
            start = time.perf_counter()
            sim.step()
            wall[k].append(time.perf_counter() - start)
            t = sim.metrics()["timings_s"]
            stages[k].append(t["total"])
            in_motion[k].append(t["motion"])
    return [[statistics.median(x[k]) for x in (wall, stages, in_motion)] for k in range(len(sims))]


names = ["built-in rigid", "Python rotation"]
sims = [ddmesh.Simulation(scene, threads=threads, motion=m) for m in (None, rotate)]
print(f"torus, spacing {spacing}, {len(sims[0].frame.cells)} cells, {threads} threads, "
      f"median of {frames} frames (the two stepped in turn)")
results = bench(sims)
for name, (wall, total, in_motion) in zip(names, results):
    print(f"{name:16s} step() {wall:.3f} s  (stages {total:.3f} s, motion stage {in_motion:.3f} s)")
extra = results[1][0] / results[0][0] - 1
in_motion = (results[1][2] - results[0][2]) / results[0][0]
print(f"the Python motion costs {100 * extra:+.1f}% a frame ({100 * in_motion:+.1f}% of a frame "
      "in the motion stage, which the two differ by)")
