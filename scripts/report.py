#!/usr/bin/python3
"""The thesis' figures from ddmesh's own measurements: plots (PNG) and one report.md.

  scripts/report.py --out DIR [--bench FILE ...] [--frame FILE ...] [--run RUNDIR ...]

--bench  JSON files of `ddmesh bench relabel --json`: a speedup table next to the thesis'
         numbers, a bar chart of relabel time per locator (its Figures 19, 26-28), and, over
         several files of one scene at different sizes, relabel time against cells
         (Figures 20-22).
--frame  JSON files of `ddmesh bench frame --json`, of one scene at several sizes: the relabel
         step and the rest of the frame against cells, per locator (Figures 20-22).
--run    run folders of `ddmesh run`: each step's time, volume, sphericity, point counts,
         sampling density and surface pieces over the frames; and, for runs of one scene with
         different --locator or --threads, the whole run's time per locator and thread count
         against cgal's (the thesis' Figures 19 and 26-28).
Uses Debian's python3-matplotlib (scripts/setup.sh --data installs it).
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

THESIS = {"relabel, serial": 2.145, "relabel, 4 cores": 3.979, "whole run, serial": 1.455,
          "whole run, parallel": 1.779}


def fail(message):
    print(f"report.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")


def bench_section(benches, out, lines):
    lines.append("## Relabeling, every locator side by side\n")
    lines.append("| scene | cells | locator | threads | total s | vs cgal | tests/query | labels differing |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for path, b in benches:
        for r in b["results"]:
            tests = r.get("inside_tests_per_query")
            lines.append(f"| {b['scene']} | {b['cells']} | {r['locator']} | {r['threads']} | "
                         f"{r['total_s']:.4f} | {r['speedup_vs_cgal']:.2f}x | "
                         f"{'-' if tests is None else f'{tests:.2f}'} | "
                         f"{r['labels_differing_from_cgal']} |")
    lines.append("\nThe thesis' published speedups over the Delaunay hierarchy, for comparison: " +
                 ", ".join(f"{k} {v}x" for k, v in THESIS.items()) + ".\n")
    # Bar chart of the largest benchmark: relabel time per locator and thread count.
    path, b = max(benches, key=lambda pb: pb[1]["cells"])
    names = sorted({r["locator"] for r in b["results"]}, key=lambda n: [r["locator"] for r in b["results"]].index(n))
    threads = sorted({r["threads"] for r in b["results"]})
    fig, ax = plt.subplots(figsize=(7, 4))
    width = 0.8 / len(threads)
    for k, t in enumerate(threads):
        times = [next((r["total_s"] for r in b["results"] if r["locator"] == n and r["threads"] == t), 0)
                 for n in names]
        ax.bar([i + k * width for i in range(len(names))], times, width, label=f"{t} thread(s)")
    ax.set_xticks([i + width * (len(threads) - 1) / 2 for i in range(len(names))], names)
    ax.set_ylabel("relabel: build + queries (s)")
    ax.set_title(f"{b['scene']}, {b['cells']} cells")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "relabel_by_locator.png"), dpi=100)
    plt.close(fig)
    lines.append("![relabel time by locator](relabel_by_locator.png)\n")
    # Scaling over sizes, when several benchmarks share a scene.
    by_scene = {}
    for path, b in benches:
        by_scene.setdefault(b["scene"], []).append(b)
    for scene, runs in by_scene.items():
        if len(runs) < 2:
            continue
        runs.sort(key=lambda b: b["cells"])
        fig, ax = plt.subplots(figsize=(7, 4))
        for n in names:
            xs, ys = [], []
            for b in runs:
                r = next((r for r in b["results"] if r["locator"] == n and r["threads"] == threads[0]), None)
                if r:
                    xs.append(b["cells"])
                    ys.append(r["total_s"])
            if xs:
                ax.loglog(xs, ys, marker="o", label=n)
        ax.set_xlabel("cells")
        ax.set_ylabel(f"relabel s ({threads[0]} thread)")
        ax.set_title(f"{scene}: relabel time against detail")
        ax.legend()
        fig.tight_layout()
        name = f"relabel_scaling_{scene}.png"
        fig.savefig(os.path.join(out, name), dpi=100)
        plt.close(fig)
        lines.append(f"![relabel scaling, {scene}]({name})\n")


def frame_section(frames, out, lines):
    lines.append("## The relabel step and the rest of the frame against detail\n")
    lines.append("Median seconds a frame of `ddmesh bench frame`; the relabel step is the locator's "
                 "build and the queries, the rest is motion, remesh and surface.\n")
    lines.append("| scene | cells | locator | threads | relabel step s | rest of frame s | relabel share |")
    lines.append("|---|---|---|---|---|---|---|")
    by_scene = {}
    for path, b in frames:
        by_scene.setdefault(b["scene"], []).append(b)
    for scene, runs in by_scene.items():
        runs.sort(key=lambda b: max(r["cells"] for r in b["results"]))
        series = {}
        for b in runs:
            for r in b["results"]:
                step = r["locator_build_s"] + r["relabel_s"]
                rest = r["frame_s"] - step
                series.setdefault((r["locator"], r["threads"]), []).append((r["cells"], step, rest))
                lines.append(f"| {scene} | {r['cells']} | {r['locator']} | {r['threads']} | {step:.4f} | "
                             f"{rest:.4f} | {100 * step / r['frame_s']:.1f}% |")
        if len(runs) < 2:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
        for (name, t), pts in series.items():
            xs = [p[0] for p in pts]
            axes[0].loglog(xs, [p[1] for p in pts], marker="o", label=f"{name}, {t} thread(s)")
            axes[1].loglog(xs, [p[2] for p in pts], marker="o", label=f"{name}, {t} thread(s)")
        axes[0].set_title(f"{scene}: relabel step")
        axes[1].set_title(f"{scene}: rest of the frame")
        for a in axes:
            a.set_xlabel("cells")
            a.legend()
        axes[0].set_ylabel("seconds a frame")
        fig.tight_layout()
        name = f"frame_scaling_{scene}.png"
        fig.savefig(os.path.join(out, name), dpi=100)
        plt.close(fig)
        lines.append(f"\n![relabel step and rest of the frame against cells, {scene}]({name})\n")
    lines.append("")


def sphericity(m):
    """pi^(1/3) (6V)^(2/3) / A: 1 for a sphere, 0.806 for a cube."""
    return math.pi ** (1 / 3) * (6 * max(m["volume"], 0)) ** (2 / 3) / m["area"] if m.get("area") else None


def run_section(runs, out, lines):
    lines.append("## Runs\n")
    for path, rows in runs:
        name = os.path.basename(os.path.normpath(path))
        frames = [r["frame"] for r in rows]
        materials = sorted({k for r in rows for k in r["materials"]}, key=int)
        def per_material(ax, value, ylabel, title):
            for m in materials:
                ax.plot(frames, [value(r["materials"][m]) if m in r["materials"] else None for r in rows],
                        label=f"material {m}")
            ax.set_xlabel("frame")
            ax.set_ylabel(ylabel)
            ax.legend(fontsize=7)
            ax.set_title(title)
        fig, ((a, b, c), (d, e, f)) = plt.subplots(2, 3, figsize=(14, 7))
        for step in ["motion", "remesh", "locator_build", "relabel", "repair", "surface", "output"]:
            a.plot(frames, [r["timings_s"].get(step, 0) for r in rows], label=step)
        a.set_xlabel("frame")
        a.set_ylabel("seconds")
        a.legend(fontsize=7)
        a.set_title(f"{name}: time per step")
        per_material(b, lambda m: m["volume"], "volume", "volume per material")
        per_material(c, sphericity, "sphericity", "sphericity pi^(1/3) (6V)^(2/3) / A")
        d.plot(frames, [r["vertices"] for r in rows], label="all points")
        for m in materials:
            d.plot(frames, [r["materials"][m]["vertices"] if m in r["materials"] else None for r in rows],
                   label=f"surface points, material {m}")
        d.set_xlabel("frame")
        d.set_ylabel("points")
        d.legend(fontsize=7)
        d.set_title("point counts")
        per_material(e, lambda m: m["vertices"] / m["area"] if m.get("area") else None,
                     "surface points per unit area", "surface sampling density")
        per_material(f, lambda m: m["components"], "components", "surface pieces")
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"run_{name}.png"), dpi=90)
        plt.close(fig)
        closed = all(m["closed"] for r in rows for m in r["materials"].values())
        lines.append(f"- `{name}`: {len(rows)} frames, {rows[0]['cells']} to {rows[-1]['cells']} cells, "
                     f"every surface closed: {'yes' if closed else 'no'}")
        for m in materials:
            seq = [r["materials"][m]["components"] if m in r["materials"] else 0 for r in rows]
            changes = [(rows[k]["frame"], seq[k - 1], seq[k]) for k in range(1, len(seq)) if seq[k] != seq[k - 1]]
            first, last = rows[0]["materials"].get(m), rows[-1]["materials"].get(m)
            text = f"  - material {m}: volume {first['volume']:.4g} -> {last['volume']:.4g}" if first and last else f"  - material {m}"
            if first and last and sphericity(first) and sphericity(last):
                text += f", sphericity {sphericity(first):.3f} -> {sphericity(last):.3f}"
            text += f", components changed {len(changes)} times"
            if changes:
                text += " (first: " + ", ".join(f"frame {fr}: {a} -> {b}" for fr, a, b in changes[:4]) + ")"
            lines.append(text)
        lines.append(f"\n![{name}](run_{name}.png)\n")


def whole_runs_section(runs, out, lines):
    """Total time of whole runs of one scene, per locator and thread count, against cgal."""
    by_scene = {}
    for path, rows in runs:
        try:
            with open(os.path.join(path, "run.json")) as f:
                info = json.load(f)
        except (OSError, ValueError):
            continue
        if info.get("status") != "complete":
            continue
        s = info["settings"]
        steps = sum(r["timings_s"]["total"] - r["timings_s"].get("output", 0) for r in rows)
        relabel = sum(r["timings_s"]["locator_build"] + r["timings_s"]["relabel"] for r in rows)
        by_scene.setdefault(info["scene"].get("name", "scene"), []).append(
            (s["locator"], s["threads"], steps, relabel, len(rows)))
    scenes = {k: v for k, v in by_scene.items() if len({(l, t) for l, t, *_ in v}) > 1}
    if not scenes:
        return
    lines.append("## Whole runs, per locator\n")
    lines.append("Seconds of every frame's steps but output (motion and resampling, remesh, locator "
                 "build, relabel, repair, surface), summed over the run.\n")
    for scene, entries in scenes.items():
        lines.append("| scene | frames | locator | threads | run s | relabel step s | run vs cgal | relabel vs cgal |")
        lines.append("|---|---|---|---|---|---|---|---|")
        base = {t: (run, rel) for l, t, run, rel, _ in entries if l == "cgal"}
        for l, t, run, rel, n in sorted(entries, key=lambda e: (e[1], e[0] != "cgal", e[0])):
            vs = f"{base[t][0] / run:.2f}x" if t in base else "-"
            vr = f"{base[t][1] / rel:.2f}x" if t in base and rel > 0 else "-"
            lines.append(f"| {scene} | {n - 1} | {l} | {t} | {run:.2f} | {rel:.2f} | {vs} | {vr} |")
        fig, ax = plt.subplots(figsize=(7, 4))
        locators = sorted({l for l, *_ in entries}, key=lambda l: (l != "cgal", l))
        threads = sorted({t for _, t, *_ in entries})
        width = 0.8 / len(threads)
        for k, t in enumerate(threads):
            ax.bar([i + k * width for i in range(len(locators))],
                   [next((run for l, tt, run, *_ in entries if l == name and tt == t), 0) for name in locators],
                   width, label=f"{t} thread(s)")
        ax.set_xticks([i + width * (len(threads) - 1) / 2 for i in range(len(locators))], locators)
        ax.set_ylabel("whole run, s")
        ax.set_title(f"{scene}: total run time")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"whole_run_{scene}.png"), dpi=90)
        plt.close(fig)
        lines.append(f"\n![{scene}: total run time](whole_run_{scene}.png)\n")
    lines.append("The thesis' published whole-run speedups over the Delaunay hierarchy: "
                 f"{THESIS['whole run, serial']}x serial, {THESIS['whole run, parallel']}x parallel.\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True)
    parser.add_argument("--bench", nargs="*", default=[])
    parser.add_argument("--frame", nargs="*", default=[])
    parser.add_argument("--run", nargs="*", default=[])
    args = parser.parse_args()
    if not args.bench and not args.frame and not args.run:
        fail("nothing to report: give --bench files, --frame files and/or --run folders")
    benches = [(p, load_json(p)) for p in args.bench]
    for p, b in benches:
        if not isinstance(b, dict) or "results" not in b or "cells" not in b:
            fail(f"{p}: not the JSON of `ddmesh bench relabel`")
    frames = [(p, load_json(p)) for p in args.frame]
    for p, b in frames:
        if not isinstance(b, dict) or "results" not in b or "peak_rss_bytes" not in b:
            fail(f"{p}: not the JSON of `ddmesh bench frame`")
    runs = []
    for d in args.run:
        path = os.path.join(d, "metrics.jsonl")
        try:
            with open(path) as f:
                rows = [json.loads(line) for line in f if line.strip()]
        except (OSError, ValueError) as e:
            fail(f"{path}: {e}")
        if not rows:
            fail(f"{path}: no frames")
        runs.append((d, rows))
    os.makedirs(args.out, exist_ok=True)
    lines = ["# ddmesh report\n"]
    if benches:
        bench_section(benches, args.out, lines)
    if frames:
        frame_section(frames, args.out, lines)
    if runs:
        whole_runs_section(runs, args.out, lines)
        run_section(runs, args.out, lines)
    tmp = os.path.join(args.out, "report.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(args.out, "report.md"))
    print(f"wrote {os.path.join(args.out, 'report.md')}")


if __name__ == "__main__":
    main()
