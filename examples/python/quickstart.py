# ddmesh from Python: a built-in scene stepped frame by frame, each frame as numpy arrays.
import ddmesh

sim = ddmesh.Simulation("two_spheres_collision", threads=2)
for frame in sim.run(frames=40, every=10):
    pieces = sim.metrics()["materials"]["1"]["components"]
    print(f"frame {frame.index}: {len(frame.points)} points, {len(frame.cells)} cells, {pieces} piece(s)")
V, F, material = sim.surface_mesh()  # the surfaces as one triangle mesh
sim.write("out/quickstart", formats=["ply", "vtu"])  # the command line's writers
