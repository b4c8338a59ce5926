"""The plan of --all: every command, per size (SIZES), as jobs (plan)."""

SIZES = {
    "quick": {"headline_cells": 100000, "cube_cells": 50000, "repeat": 1, "frames": 2,
              "y_cells": [20000, 50000, 100000], "remesh_cells": [25000, 50000, 100000],
              "remesh_other_cells": 50000, "run_frames": {"two_tori_weathering": 4,
                                                          "two_tori_collision": 4,
                                                          "two_gears_collision": 4},
              "openvdb_h": "0.05",
              "fidelity": {"enright": ["--h", "0.025", "--frames", "120"],
                           "zalesak": ["--h", "0.025", "--frames", "90"]},
              "about": "small meshes (about 100 k cells), 2 frames, every figure a single run: "
                       "the check that the report runs and produces every table and plot (CI "
                       "runs it), not the documented measurements, which are of size full"},
    "full": {"headline_cells": 3000000, "cube_cells": 1000000, "repeat": 3, "frames": 3,
             "y_cells": [50000, 100000, 200000, 400000, 800000],
             "remesh_cells": [300000, 1000000, 3000000, 10000000], "remesh_other_cells": 3000000,
             "run_frames": {"two_tori_weathering": 60, "two_tori_collision": 100,
                            "two_gears_collision": 60},
             "openvdb_h": "0.03,0.02,0.015",
             "fidelity": {"enright": [], "zalesak": []},  # the tests' own h and frames
             "about": "the documented size: about 3 M cells for the headline benchmarks, medians "
                      "of 3 runs (bench relabel, bench remesh) or of 3 frames (bench frame)"},
}
RUN_LOCATORS, RUN_THREADS = ["cgal", "region"], [1, 2]
REMESH_OTHER_SCENES = ["torus", "demo", "two_spheres_collision"]


def plan(size, with_openvdb):
    """The jobs of --all: name (its data file's stem), kind, program, arguments."""
    p = SIZES[size]
    rep, frames = str(p["repeat"]), str(p["frames"])
    jobs = []

    def job(name, kind, args, program="ddmesh"):
        if kind in ("relabel", "frame", "remesh", "vs_openvdb", "fidelity"):
            args = args + ["--json", f"data/{name}.json"]
        jobs.append({"name": name, "kind": kind, "program": program, "args": args})

    def relabel(name, scene, cells):
        job(name, "relabel", ["bench", "relabel", "--scene", scene, "--cells", str(cells),
                              "--repeat", rep, "--threads", "1,2"])

    relabel("relabel_torus", "torus", p["headline_cells"])
    relabel("relabel_cube", "cube", p["cube_cells"])
    for n in p["y_cells"]:
        relabel(f"relabel_y_{n}", "y", n)
    for scene, locators in [("torus", "cgal,grid,region"), ("cube_weathering", "cgal,region")]:
        job(f"frame_{scene}", "frame", ["bench", "frame", "--scene", scene, "--cells",
                                        str(p["headline_cells"]), "--frames", frames,
                                        "--threads", "1,2", "--locators", locators])
    for n in p["y_cells"]:
        job(f"frame_y_{n}", "frame", ["bench", "frame", "--scene", "y", "--cells", str(n),
                                      "--frames", frames, "--threads", "1",
                                      "--locators", "cgal,grid,region"])
    remesh = [("cube_weathering", n) for n in p["remesh_cells"]]
    remesh += [(s, p["remesh_other_cells"]) for s in REMESH_OTHER_SCENES]
    for scene, n in remesh:
        job(f"remesh_{scene}_{n}", "remesh", ["bench", "remesh", "--scene", scene, "--cells", str(n),
                                              "--frames", frames, "--repeat", rep, "--threads", "2"])
    for scene, n in p["run_frames"].items():
        for t in RUN_THREADS:
            for locator in RUN_LOCATORS:
                name = f"run_{scene}_{locator}_{t}"
                job(name, "run", ["run", scene, "--frames", str(n), "--locator", locator,
                                  "--threads", str(t), "--out", f"runs/{name}", "--every",
                                  "1000000", "--checkpoint-every", "0", "--quiet"])
    for test, args in p["fidelity"].items():
        job(f"fidelity_{test}", "fidelity", ["bench", test, *args, "--threads", "1,2",
                                             "--pictures", "data"])
    job("run_cube_weathering", "sphericity", ["run", "cube_weathering", "--threads", "2", "--out",
                                              "runs/run_cube_weathering", "--every", "1000000",
                                              "--checkpoint-every", "0", "--quiet"])
    if with_openvdb:
        job("vs_openvdb", "vs_openvdb", ["--h", p["openvdb_h"], "--threads", "1,2"],
            program="ddmesh_vs_openvdb")
    return jobs
