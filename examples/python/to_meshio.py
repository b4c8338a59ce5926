# A run's frames into meshio (any format it writes) and the surfaces into matplotlib.
#
#   PYTHONPATH=build/python /usr/bin/python3 examples/python/to_meshio.py [OUT_DIR]
import pathlib
import sys

import meshio

import ddmesh

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/to_meshio")
out.mkdir(parents=True, exist_ok=True)
sim = ddmesh.Simulation("torus", threads=2)
for frame in sim.run(frames=6, every=3):
    mesh = frame.to_meshio()  # tetra cells, cell data "material", point data "id", ...
    inside = mesh.cell_data["material"][0] != 0
    print(f"frame {frame.index}: {inside.sum()} of {len(frame.cells)} cells inside the torus")
    meshio.write(out / f"frame_{frame.index:05d}.vtk", mesh)

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
V, F, material = sim.surface_mesh()
ax = plt.figure(figsize=(6, 5)).add_subplot(projection="3d")
ax.plot_trisurf(V[:, 0], V[:, 1], V[:, 2], triangles=F, color=(0.85, 0.55, 0.3), linewidth=0)
ax.set_box_aspect(V.max(axis=0) - V.min(axis=0))
plt.savefig(out / "surface.png", dpi=100)
print(f"wrote {out}/frame_*.vtk and {out}/surface.png")
