"""The plots of the pages: each function draws one figure with matplotlib's pyplot (plt) from
what its section has read, and returns it (Page.plot saves it)."""
import math

from .data import sphericity, stages_of


def relabel_bars(plt, b, names, threads):
    """Relabel time per locator, a bar a thread count, of one `bench relabel`."""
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
    return fig


def relabel_scaling(plt, runs, scene, names, t0):
    """Relabel time against cells, a line a locator, on t0 threads."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for n in names:
        pts = [(b["cells"], r["total_s"]) for b in runs for r in b["results"]
               if r["locator"] == n and r["threads"] == t0]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker="o", label=n)
    ax.set_xlabel("cells")
    ax.set_ylabel(f"relabel s ({t0} thread)")
    ax.set_title(f"{scene}: relabel time against detail")
    ax.legend()
    return fig


def frame_scaling(plt, series, scene):
    """series: (locator, threads) -> (cells, relabel step s, rest of the frame s); the two
    against cells side by side."""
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
    return fig


def frame_steps(plt, b, cells):
    """The steps of a frame of one `bench frame`, stacked, a bar a locator and thread count."""
    fig, ax = plt.subplots(figsize=(7, 4))
    labels = [f"{r['locator']}\n{r['threads']} thr." for r in b["results"]]
    bottom = [0.0] * len(labels)
    for s in stages_of(b, f"`bench frame` of {b['scene']}"):
        values = [r[s + "_s"] for r in b["results"]]
        ax.bar(range(len(labels)), values, 0.6, bottom=bottom, label=s)
        bottom = [x + y for x, y in zip(bottom, values)]
    ax.set_xticks(range(len(labels)), labels)
    ax.set_ylabel("seconds a frame")
    ax.set_title(f"{b['scene']}, {cells} cells: the steps of a frame")
    ax.legend(fontsize=7)
    return fig


def remesh_scaling(plt, summaries, scene):
    """Remesh times against cells (remesh_summary's), and the local update per dead cell."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    xs = [s["cells"] for s in summaries]
    axes[0].loglog(xs, [s["serial_s"] for s in summaries], marker="o", label="serial rebuild")
    for t in sorted({t for s in summaries for t in s["parallel_s"]}):
        axes[0].loglog(xs, [s["parallel_s"].get(t, math.nan) for s in summaries], marker="o",
                       label=f"parallel rebuild, {t} threads")
    axes[0].loglog(xs, [s["local_s"] for s in summaries], marker="o", label="local update")
    axes[0].set_xlabel("cells")
    axes[0].set_ylabel("seconds")
    axes[0].set_title(f"{scene}: remesh time against cells")
    axes[0].legend(fontsize=8)
    axes[1].loglog(xs, [1e6 * s["per_dead_s"] for s in summaries], marker="o")
    axes[1].set_xlabel("cells")
    axes[1].set_ylabel("local update, µs per dead cell")
    axes[1].set_title(f"{scene}: local update per changed cell")
    return fig


def per_material(ax, rows, frames, materials, value, ylabel, title):
    """value(a material's metrics) over the frames, a line a material."""
    for m in materials:
        ax.plot(frames, [value(r["materials"][m]) if m in r["materials"] else None for r in rows],
                label=f"material {m}")
    ax.set_xlabel("frame")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    ax.set_title(title)


def run_curves(plt, name, stages, rows, frames, materials):
    """A run's curves over its frames (rows of metrics.jsonl): step times, volume, sphericity,
    points, surface sampling density, surface pieces."""
    fig, ((a, b, c), (d, e, f)) = plt.subplots(2, 3, figsize=(14, 7))
    for step in stages:
        a.plot(frames, [r["timings_s"].get(step, 0) for r in rows], label=step)
    a.set_xlabel("frame")
    a.set_ylabel("seconds")
    a.legend(fontsize=7)
    a.set_title(f"{name}: time per step")
    per_material(b, rows, frames, materials, lambda m: m["volume"], "volume", "volume per material")
    per_material(c, rows, frames, materials, sphericity, "sphericity",
                 "sphericity pi^(1/3) (6V)^(2/3) / A")
    d.plot(frames, [r["vertices"] for r in rows], label="all points")
    for m in materials:
        d.plot(frames, [r["materials"][m]["vertices"] if m in r["materials"] else None for r in rows],
               label=f"surface points, material {m}")
    d.set_xlabel("frame")
    d.set_ylabel("points")
    d.legend(fontsize=7)
    d.set_title("point counts")
    per_material(e, rows, frames, materials,
                 lambda m: m["vertices"] / m["area"] if m.get("area") else None,
                 "surface points per unit area", "surface sampling density")
    per_material(f, rows, frames, materials, lambda m: m["components"], "components",
                 "surface pieces")
    return fig


def whole_run_bars(plt, entries, scene):
    """Total time of whole runs of one scene (whole_run_entries'), a bar a thread count."""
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
    return fig


def openvdb_times(plt, series, t_max, target):
    """series: method (and setting) -> (h, seconds to the target sphericity) on t_max threads."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for key, pts in series.items():
        pts.sort()
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker="o", label=key)
    ax.set_xlabel("h")
    ax.set_ylabel(f"seconds to sphericity {target}, {t_max} threads")
    ax.set_title("the weathering cube: ddmesh and OpenVDB")
    ax.legend(fontsize=8)
    return fig
