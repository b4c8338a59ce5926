"""The JSON report.py reads, and everything that knows its shapes by dict key: loading OUT/data
(the manifest and a JSON a job) and --out's files, and the figures the pages take from them."""
import json
import math
import os
import statistics

from .errors import fail
from .plan import SIZES, plan


def stages_of(source, what):
    """The names of a frame's stages in order, as ddmesh writes them beside its timings: a
    `bench frame` JSON's "stages" (each a key STAGE_s of its results) or run.json's (each a key
    of metrics.jsonl's timings_s). `what` names the source in the message if it has none."""
    stages = source.get("stages") if isinstance(source, dict) else None
    if not (isinstance(stages, list) and stages and all(isinstance(s, str) for s in stages)):
        fail(f"{what}: no \"stages\" (written by a ddmesh before issue 30): measure it again")
    return stages


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def read_metrics(path):
    """The rows of a run's metrics.jsonl, one a frame."""
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def load_data(out):
    """The manifest and every job's JSON, by job name; exit 2 when a file is missing."""
    manifest = load_json(os.path.join(out, "data", "manifest.json"))
    if not isinstance(manifest, dict) or "jobs" not in manifest or manifest.get("size") not in SIZES:
        fail(f"{os.path.join(out, 'data', 'manifest.json')}: not the manifest of `report.py --all`")
    data = {j["name"]: load_json(os.path.join(out, "data", j["file"])) for j in manifest["jobs"]}
    return manifest, data


def missing_jobs(manifest):
    """Jobs of the manifest's size that it lacks (every table needs its data)."""
    have = {j["name"] for j in manifest["jobs"]}
    with_openvdb = "vs_openvdb" in have
    return [j["name"] for j in plan(manifest["size"], with_openvdb) if j["name"] not in have]


def jobs_of_kind(manifest, kind):
    return [j for j in manifest["jobs"] if j["kind"] == kind]


def commit_text(manifest):
    return manifest["commit"] + ("-dirty" if manifest["dirty"] else "")


def load_bench_files(paths, key, command):
    """The JSON of `ddmesh COMMAND --json` in each of paths; exit 2 on a file without "results"
    or without `key`."""
    benches = [(p, load_json(p)) for p in paths]
    for p, b in benches:
        if not isinstance(b, dict) or "results" not in b or key not in b:
            fail(f"{p}: not the JSON of `ddmesh {command}`")
    return [b for _, b in benches]


def load_run_folders(dirs):
    """(folder, run.json, rows of metrics.jsonl) of each folder of `ddmesh run`; run.json is {}
    when it cannot be read, a folder without frames exits 2."""
    runs = []
    for d in dirs:
        path = os.path.join(d, "metrics.jsonl")
        try:
            rows = read_metrics(path)
        except (OSError, ValueError) as e:
            fail(f"{path}: {e}")
        if not rows:
            fail(f"{path}: no frames")
        try:
            with open(os.path.join(d, "run.json")) as f:
                info = json.load(f)
        except (OSError, ValueError):
            info = {}
        runs.append((d, info, rows))
    return runs


def median(values):
    return statistics.median(values)


def group_by_scene(items, size):
    by_scene = {}
    for b in items:
        by_scene.setdefault(b["scene"], []).append(b)
    for runs in by_scene.values():
        runs.sort(key=size)
    return by_scene


def frame_cells(b):
    return max(r["cells"] for r in b["results"])


def fastest(b, threads):
    rows = [r for r in b["results"] if r["threads"] == threads and r["locator"] != "cgal"]
    return max(rows, key=lambda r: r["speedup_vs_cgal"])


def speed(b, locator, threads):
    return next(r["speedup_vs_cgal"] for r in b["results"] if r["locator"] == locator and r["threads"] == threads)


def frame_ratio(b, locator, threads):
    rows = {(r["locator"], r["threads"]): r["frame_s"] for r in b["results"]}
    return rows[("cgal", threads)] / rows[(locator, threads)]


def remesh_summary(b):
    """Medians over the frames of one `bench remesh` file."""
    rows = b["results"]
    threads = sorted({int(t) for r in rows for t in r["parallel_s"]})

    def dead(r):
        return r["dead_cells"] if "dead_cells" in r else r["dead_share"] * r["cells"]

    parts = {}
    for r in rows:
        p = r.get("local_parts_s")
        if isinstance(p, dict):
            for k, v in p.items():
                parts.setdefault(k, []).append(v)
        elif p is not None:
            parts.setdefault("parts", []).append(p)
    return {"scene": b["scene"], "frames": len(rows), "cells": median([r["cells"] for r in rows]),
            "points": median([r["points"] for r in rows]),
            "serial_s": median([r["serial_s"] for r in rows]),
            "parallel_s": {t: median([r["parallel_s"][str(t)] for r in rows]) for t in threads},
            "local_s": median([r["local_s"] for r in rows]),
            "kept": median([r["cells_kept"] for r in rows]),
            "dead": median([dead(r) for r in rows]),
            "per_dead_s": median([r["local_s"] / dead(r) for r in rows if dead(r) > 0] or [math.nan]),
            "parts": {k: median(v) for k, v in parts.items()},
            "identical": all(r["identical"] for r in rows if not r["fallback"]),
            "fallbacks": sorted({r["fallback"] for r in rows if r["fallback"]})}


def cube_remesh_names(data):
    """The jobs of `bench remesh` of cube_weathering, by cells."""
    return sorted((n for n in data if n.startswith("remesh_cube_weathering_")),
                  key=lambda n: data[n]["results"][0]["cells"])


def sphericity(m):
    """pi^(1/3) (6V)^(2/3) / A: 1 for a sphere, 0.806 for a cube."""
    return math.pi ** (1 / 3) * (6 * max(m["volume"], 0)) ** (2 / 3) / m["area"] if m.get("area") else None


def whole_run_entries(runs):
    """runs: (run.json, rows). Complete runs grouped by scene: (locator, threads, run s, relabel s, frames)."""
    by_scene = {}
    for info, rows in runs:
        if info.get("status") != "complete":
            continue
        s = info["settings"]
        steps = sum(r["timings_s"]["total"] - r["timings_s"].get("output", 0) for r in rows)
        relabel = sum(r["timings_s"]["locator_build"] + r["timings_s"]["relabel"] for r in rows)
        by_scene.setdefault(info["scene"].get("name", "scene"), []).append(
            (s["locator"], s["threads"], steps, relabel, len(rows)))
    return {k: v for k, v in by_scene.items() if len({(l, t) for l, t, *_ in v}) > 1}


def whole_run_ratios(entries):
    """(locator, threads) -> (run vs cgal, relabel vs cgal) for one scene."""
    base = {t: (run, rel) for l, t, run, rel, _ in entries if l == "cgal"}
    return {(l, t): (base[t][0] / run, base[t][1] / rel if rel > 0 else math.nan)
            for l, t, run, rel, _ in entries if t in base}


def run_speedups(data, manifest, locator, threads):
    """Whole runs with `locator` against cgal's at `threads`, one a scene."""
    runs = [(data[j["name"]]["run"], data[j["name"]]["metrics"])
            for j in jobs_of_kind(manifest, "run")]
    return [whole_run_ratios(e)[(locator, threads)][0] for e in whole_run_entries(runs).values()]
