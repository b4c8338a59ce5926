# Two spheres driven into each other by a velocity field written in Python, until they merge.
#
#   PYTHONPATH=build/python /usr/bin/python3 examples/python/swirl_merge.py [OUT_DIR]
#
# The field: a swirl about the x axis, the line through both centers, and a drive along it,
# each sphere's points toward the other; a point inside the second sphere, as it has moved so
# far, is driven with that sphere, so that the first one's front is carried along where they
# overlap. The motion is
# registered as "swirl" and named by the scene; ddmesh calls it once per frame with the whole
# frame's arrays (numpy, vectorised), then resamples, remeshes, relabels and repairs.
import sys

import numpy as np

import ddmesh

LATTICE = 1  # VertexFlag: an air lattice point, which stays where it is


class Swirl:
    def __init__(self, params):
        self.centers = np.array(params["centers"], dtype=float)  # (2, 3) in frame 0
        self.velocities = np.array(params["velocities"], dtype=float)  # (2, 3) a frame
        self.radius = float(params["radius"])
        self.turn = np.radians(params.get("degrees_per_frame", 6.0))  # the swirl about x

    def __call__(self, frame, index):
        p = frame.points
        centers = self.centers + (index - 1) * self.velocities  # where the spheres are now
        owner = frame.object.copy()
        owner[np.linalg.norm(p - centers[1], axis=1) < self.radius] = 1
        moving = (owner >= 0) & ((frame.flags & LATTICE) == 0)
        c, s = np.cos(self.turn), np.sin(self.turn)
        x, y, z = p[moving].T
        swirled = np.column_stack([x, c * y - s * z, s * y + c * z])
        moved = p.copy()
        moved[moving] = swirled + self.velocities[owner[moving]]
        return moved


scene = {
    "name": "swirl_merge", "spacing": 0.06, "frames": 16, "seed": 1,
    "domain": {"min": [-1.6, -1, -1], "max": [1.6, 1, 1]},
    "objects": [
        {"shape": "sphere", "radius": 0.5, "material": 1, "color": [0.85, 0.55, 0.3],
         "transform": {"translate": [-0.7, 0, 0]}},
        {"shape": "sphere", "radius": 0.5, "material": 1, "color": [0.3, 0.55, 0.85],
         "transform": {"translate": [0.7, 0, 0]}}],
    "motion": {"type": "swirl", "centers": [[-0.7, 0, 0], [0.7, 0, 0]],
               "velocities": [[0.03, 0, 0], [-0.03, 0, 0]], "radius": 0.5},
}

if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "out/swirl_merge"
    ddmesh.register_motion("swirl", Swirl)
    sim = ddmesh.Simulation(scene, threads=2)
    for frame in sim.run(out=out, formats=["ply", "vtu"]):
        m = sim.metrics()["materials"]["1"]
        print(f"frame {frame.index:2d}: {m['components']} piece(s), closed {m['closed']}, "
              f"volume {m['volume']:.3f}")
        if m["components"] == 1:
            print(f"merged at frame {frame.index}; frames in {out}/frames")
            break
