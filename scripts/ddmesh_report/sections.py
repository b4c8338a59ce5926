"""The sections of the pages, Markdown and plots from the JSON only: relabeling, frames,
remeshing, runs, whole runs, against OpenVDB, fidelity, and the summary of speedups."""
from . import plots
from .data import (commit_text, fastest, frame_cells, frame_ratio, group_by_scene, run_speedups,
                   speed, sphericity, stages_of, whole_run_entries, whole_run_ratios)
from .page import cells_text, num, ratio, ratio_range

THESIS = {"relabel, serial": 2.145, "relabel, 4 cores": 3.979, "whole run, serial": 1.455,
          "whole run, parallel": 1.779}


def provenance(jobs, manifest):
    """The commands, commit and date behind a table (every job in `jobs`)."""
    if not manifest:
        return []
    dates = sorted({j["started"][:10] for j in jobs})
    when = f"commit `{commit_text(manifest)}`, {' to '.join(dict.fromkeys([dates[0], dates[-1]]))}"
    if len(jobs) == 1:
        return [f"Made by `{jobs[0]['command']}` at {when}.\n"]
    return [f"Made by these commands at {when}:\n", "```"] + [j["command"] for j in jobs] + ["```\n"]


def relabel_table(page, b):
    page.add(f"{b['scene']}: {num(b['cells'])} old cells, {num(b['queries'])} queries, "
             f"{num(b['points'])} points, after {b['warmup_frames']} warm-up frames; each figure "
             f"the median of {b['repeat']} run(s). \"by region\": queries labeled from their grid "
             "cell's region, with no inside test.\n")
    page.add("| locator | threads | build s | query s | total s | ns/query | tests/query | "
             "steps/query | by region | memory MB | vs cgal | × floor | labels differing |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in b["results"]:
        tests, steps = r.get("inside_tests_per_query"), r.get("walk_steps_per_query")
        region = r.get("labeled_by_region_fraction", 0)
        vs = ratio(r["speedup_vs_cgal"])
        page.add(f"| {r['locator']} | {r['threads']} | {r['build_s']:.4f} | {r['query_s']:.4f} | "
                 f"{r['total_s']:.4f} | {r['ns_per_query']:.0f} | "
                 f"{'–' if tests is None else f'{tests:.2f}'} | "
                 f"{'–' if steps is None else f'{steps:.2f}'} | "
                 f"{f'{100 * region:.1f}%' if region else '–'} | "
                 f"{r['memory_bytes'] / 1e6:.1f} | {vs if r['locator'] == 'cgal' else f'**{vs}**'} | "
                 f"{r['multiple_of_floor']:.1f} | {r['labels_differing_from_cgal']} |")
    floors = b.get("floor_s_by_threads", {})
    page.add("", "Floor (the reverse-advected circumcenters alone): " +
             ", ".join(f"{f:.4f} s on {t} thread(s)" for t, f in sorted(floors.items(), key=lambda i: int(i[0]))) +
             f". The `cgal` row's build is the extra remesh time the hierarchy costs "
             f"({max(0.0, b['remesh_hierarchy_s'] - b['remesh_compact_s']):.4f} s).\n")


def relabel_bar_plot(page, b, name):
    names = list(dict.fromkeys(r["locator"] for r in b["results"]))
    threads = sorted({r["threads"] for r in b["results"]})
    page.plot(name, f"relabel time by locator, {b['scene']}", plots.relabel_bars, b, names, threads)


def relabel_scaling_plot(page, runs, name):
    """Relabel time against cells over benchmarks of one scene, every locator, fewest threads."""
    scene = runs[0]["scene"]
    names = list(dict.fromkeys(r["locator"] for b in runs for r in b["results"]))
    t0 = min(r["threads"] for b in runs for r in b["results"])
    page.plot(name, f"relabel time against cells, {scene}", plots.relabel_scaling, runs, scene,
              names, t0)


def relabel_detail_table(page, runs):
    """Speedups against cgal over benchmarks of one scene (runs, by cells), every thread count."""
    names = [n for n in dict.fromkeys(r["locator"] for b in runs for r in b["results"]) if n != "cgal"]
    threads = sorted({r["threads"] for b in runs for r in b["results"]})
    page.add("Speedup against `cgal` in the same run, " + " / ".join(f"{t} thread(s)" for t in threads) + ":\n")
    page.add("| cells | " + " | ".join(names) + " | cgal total s |", "|---" * (len(names) + 2) + "|")
    for b in runs:
        cell = lambda n: " / ".join(f"{r['speedup_vs_cgal']:.2f}" for t in threads for r in b["results"]  # noqa: E731
                                    if r["locator"] == n and r["threads"] == t) or "–"
        page.add(f"| {b['cells']} | " + " | ".join(cell(n) for n in names) + " | " +
                 " / ".join(f"{r['total_s']:.4f}" for t in threads for r in b["results"]
                            if r["locator"] == "cgal" and r["threads"] == t) + " |")
    page.add("")


def bench_section(page, benches):
    """--out mode: every relabel benchmark given, a bar chart, and scaling over sizes."""
    page.add("## Relabeling, every locator side by side\n")
    page.add("| scene | cells | locator | threads | total s | vs cgal | tests/query | labels differing |",
             "|---|---|---|---|---|---|---|---|")
    for b in benches:
        for r in b["results"]:
            tests = r.get("inside_tests_per_query")
            page.add(f"| {b['scene']} | {b['cells']} | {r['locator']} | {r['threads']} | "
                     f"{r['total_s']:.4f} | {r['speedup_vs_cgal']:.2f}x | "
                     f"{'-' if tests is None else f'{tests:.2f}'} | "
                     f"{r['labels_differing_from_cgal']} |")
    page.add("\nThe thesis' published speedups over the Delaunay hierarchy, for comparison: " +
             ", ".join(f"{k} {v}x" for k, v in THESIS.items()) + ".\n")
    relabel_bar_plot(page, max(benches, key=lambda b: b["cells"]), "relabel_by_locator.png")
    for scene, runs in group_by_scene(benches, lambda b: b["cells"]).items():
        if len(runs) > 1:
            relabel_scaling_plot(page, runs, f"relabel_scaling_{scene}.png")


def frame_section(page, frames, heading=True):
    """The relabel step and the rest of the frame against cells, per scene (Figures 20-22)."""
    if heading:
        page.add("## The relabel step and the rest of the frame against detail\n")
    relabel = ("locator_build", "relabel")  # the relabel step's stages
    rest = [s for s in stages_of(frames[0], f"`bench frame` of {frames[0]['scene']}")
            if s not in relabel]
    page.add("Median seconds a frame of `ddmesh bench frame`; the relabel step is the locator's "
             f"build and the queries, the rest is {', '.join(rest[:-1])} and {rest[-1]}.\n")
    page.add("| scene | cells | locator | threads | relabel step s | rest of frame s | relabel share |",
             "|---|---|---|---|---|---|---|")
    for scene, runs in group_by_scene(frames, frame_cells).items():
        series = {}
        for b in runs:
            for r in b["results"]:
                step = sum(r[s + "_s"] for s in relabel)
                others = r["frame_s"] - step
                series.setdefault((r["locator"], r["threads"]), []).append((r["cells"], step, others))
                page.add(f"| {scene} | {r['cells']} | {r['locator']} | {r['threads']} | {step:.4f} | "
                         f"{others:.4f} | {100 * step / r['frame_s']:.1f}% |")
        if len(runs) < 2:
            continue
        page.add("")
        page.plot(f"frame_scaling_{scene}.png",
                  f"relabel step and rest of the frame against cells, {scene}",
                  plots.frame_scaling, series, scene)
    page.add("")


def whole_frame_table(page, b):
    """Every step of the frame per locator and thread count, and the frame against cgal's."""
    cells = frame_cells(b)
    page.add(f"{b['scene']}, {num(cells)} cells; median seconds of {b['frames']} frames. The `cgal` "
             "row is the Tychonievich & Jones pipeline (a full serial rebuild with the Delaunay "
             "hierarchy, then its `locate`); the others are `ddmesh run`'s pipeline (local "
             "remesh, the locator named). \"motion\" includes the resampling; the relabel share "
             "is build plus relabel over the frame.\n")
    stages = stages_of(b, f"`bench frame` of {b['scene']}")
    heads = [{"locator_build": "build"}.get(s, s) for s in stages]  # (a shorter column)
    page.add("| locator | threads | " + " | ".join(heads) + " | frame | relabel share | frame vs T&J |",
             "|---|---|" + "---|" * len(stages) + "---|---|---|")
    base = {r["threads"]: r["frame_s"] for r in b["results"] if r["locator"] == "cgal"}
    for r in b["results"]:
        vs = ratio(base[r["threads"]] / r["frame_s"]) if r["threads"] in base else "–"
        page.add(f"| {r['locator']} | {r['threads']} | " +
                 " | ".join(f"{r[s + '_s']:.3f}" for s in stages) +
                 f" | {r['frame_s']:.3f} | {100 * r['relabel_share']:.1f}% | "
                 f"{vs if r['locator'] == 'cgal' else f'**{vs}**'} |")
    page.add("", f"Peak resident memory of the benchmark's process: "
             f"{b['peak_rss_bytes'] / 2 ** 20:.0f} MiB, {b['peak_bytes_per_cell']:.0f} bytes a "
             "cell (old and new frame together).\n")

    page.plot(f"whole_frame_{b['scene']}.png", f"the steps of a frame, {b['scene']}",
              plots.frame_steps, b, cells)


LOCAL_PARTS = ["cavity", "triangulate", "splice", "canonical"]  # the local update's, in order


def remesh_table(page, summaries):
    threads = sorted({t for s in summaries for t in s["parallel_s"]})
    parts = sorted({k for s in summaries for k in s["parts"]},
                   key=lambda k: (LOCAL_PARTS.index(k) if k in LOCAL_PARTS else len(LOCAL_PARTS), k))
    page.add("| scene | cells | points | serial rebuild s | " +
             " | ".join(f"parallel rebuild s, {t} thr." for t in threads) +
             " | local update s | local vs serial | cells kept | dead cells | "
             "local µs per dead cell | " + "".join(f"local: {k} s | " for k in parts) +
             "same arrays as a rebuild |",
             "|---" * (10 + len(threads) + len(parts)) + "|")
    for s in summaries:
        page.add(f"| {s['scene']} | {num(s['cells'])} | {num(s['points'])} | {s['serial_s']:.3f} | " +
                 " | ".join(f"{s['parallel_s'][t]:.3f}" if t in s["parallel_s"] else "–" for t in threads) +
                 f" | {s['local_s']:.3f} | **{ratio(s['serial_s'] / s['local_s'])}** | "
                 f"{100 * s['kept']:.2f}% | {num(s['dead'])} | {1e6 * s['per_dead_s']:.2f} | " +
                 "".join(f"{s['parts'][k]:.3f} | " if k in s["parts"] else "– | " for k in parts) +
                 ("yes" if s["identical"] else "**no**") +
                 (f" (gave up: {'; '.join(s['fallbacks'])})" if s["fallbacks"] else "") + " |")
    page.add("")


def remesh_scaling_plot(page, summaries, name):
    scene = summaries[0]["scene"]
    page.plot(name, f"remesh time against cells, {scene}", plots.remesh_scaling, summaries, scene)


def run_section(page, runs, heading="## Runs\n"):
    """runs: (name, run.json, rows of metrics.jsonl). Each run's curves over its frames."""
    if heading:
        page.add(heading)
    for name, info, rows in runs:
        frames = [r["frame"] for r in rows]
        materials = sorted({k for r in rows for k in r["materials"]}, key=int)
        closed = all(m["closed"] for r in rows for m in r["materials"].values())
        page.add(f"- `{name}`: {len(rows)} frames, {rows[0]['cells']} to {rows[-1]['cells']} cells, "
                 f"every surface closed: {'yes' if closed else 'no'}")
        for m in materials:
            page.add(material_line(rows, m))
        page.add("")
        stages = stages_of(info, f"{name}'s run.json")
        page.plot(f"run_{name}.png", name, plots.run_curves, name, stages, rows, frames, materials,
                  dpi=90)


def material_line(rows, m):
    """Material m of a run, its first frame against its last: volume, sphericity and surface
    sampling density, and the changes of its number of pieces."""
    seq = [r["materials"][m]["components"] if m in r["materials"] else 0 for r in rows]
    changes = [(rows[k]["frame"], seq[k - 1], seq[k]) for k in range(1, len(seq)) if seq[k] != seq[k - 1]]
    first, last = rows[0]["materials"].get(m), rows[-1]["materials"].get(m)
    text = f"  - material {m}: volume {first['volume']:.4g} -> {last['volume']:.4g}" if first and last else f"  - material {m}"
    if first and last and sphericity(first) and sphericity(last):
        text += shape_text(rows, m, first, last)
    text += f", components changed {len(changes)} times"
    if changes:
        text += " (first: " + ", ".join(f"frame {fr}: {a} -> {b}" for fr, a, b in changes[:4]) + ")"
    return text


def shape_text(rows, m, first, last):
    """Material m's sphericity from the first frame to the last, the first frame that reaches
    0.97, and the spread of its surface sampling density."""
    text = f", sphericity {sphericity(first):.3f} -> {sphericity(last):.3f}"
    reach = next((r["frame"] for r in rows if m in r["materials"] and
                  (sphericity(r["materials"][m]) or 0) >= 0.97), None)
    if reach is not None:
        at = next(r for r in rows if r["frame"] == reach)["materials"][m]
        text += (f" (0.97 first at frame {reach}, volume "
                 f"{100 * (at['volume'] / first['volume'] - 1):+.1f}% there)")
    density = [r["materials"][m]["vertices"] / r["materials"][m]["area"] for r in rows
               if m in r["materials"] and r["materials"][m].get("area")]
    d0 = first["vertices"] / first["area"]
    text += (f", surface points per area {100 * (min(density) / d0 - 1):+.1f}% to "
             f"{100 * (max(density) / d0 - 1):+.1f}% of frame {rows[0]['frame']}'s")
    return text


def whole_runs_section(page, runs, heading=True):
    """Total time of whole runs of one scene, per locator and thread count, against cgal."""
    scenes = whole_run_entries(runs)
    if not scenes:
        return
    if heading:
        page.add("## Whole runs, per locator\n")
    page.add("Seconds of every frame's steps but output (motion and resampling, remesh, locator "
             "build, relabel, repair, surface), summed over the run.\n")
    for scene, entries in scenes.items():
        page.add("| scene | frames | locator | threads | run s | relabel step s | run vs cgal | relabel vs cgal |",
                 "|---|---|---|---|---|---|---|---|")
        ratios = whole_run_ratios(entries)
        for l, t, run, rel, n in sorted(entries, key=lambda e: (e[1], e[0] != "cgal", e[0])):
            vs, vr = (ratio(x) for x in ratios[(l, t)]) if (l, t) in ratios else ("-", "-")
            page.add(f"| {scene} | {n - 1} | {l} | {t} | {run:.2f} | {rel:.2f} | {vs} | {vr} |")

        page.add("")
        page.plot(f"whole_run_{scene}.png", f"{scene}: total run time", plots.whole_run_bars,
                  entries, scene, dpi=90)
    page.add("The thesis' published whole-run speedups over the Delaunay hierarchy: "
             f"{THESIS['whole run, serial']}x serial, {THESIS['whole run, parallel']}x parallel.\n")


def vs_openvdb_section(page, v, jobs, manifest):
    page.add("## Weathering against OpenVDB's level sets\n")
    page.add(f"A unit cube weathers until its sphericity reaches {v['target_sphericity']}: OpenVDB "
             "as a narrow-band level set at voxel size h (half width 3), repeated "
             "`tools::LevelSetFilter::meanCurvature()` steps; ddmesh's `weathering` motion on "
             "the same cube at spacing h (`normalize` and `erode`), every surface closed in "
             "every frame, at the scene format's defaults (\"scene defaults\": rate "
             f"{v['scene_defaults']['rate']}, air lattice {v['scene_defaults']['lattice_spacing']} h) "
             "and at the setting tuned for this race (\"tuned\"). One process, one run each. "
             "`size`: OpenVDB's active voxels, ddmesh's surface points at the end.\n")
    page.add(*provenance(jobs, manifest))
    vs_openvdb_table(page, v)
    t_max = max(r["threads"] for r in v["results"])
    series = {}
    for r in v["results"]:
        if r["threads"] == t_max:
            key = r["method"] + (f", {r['setting']}" if "setting" in r else "")
            series.setdefault(key, []).append((r["h"], r["seconds"]))
    if len({r["h"] for r in v["results"]}) > 1:
        page.plot("vs_openvdb.png", "time to the target sphericity against h, log axes",
                  plots.openvdb_times, series, t_max, v["target_sphericity"])


def vs_openvdb_table(page, v):
    """Each method's time to the target sphericity, against OpenVDB's at the same h and threads."""
    page.add("| method | setting | h | threads | seconds | steps/frames | final volume | "
             "sphericity | closed | size | speed vs openvdb |", "|---|---|---|---|---|---|---|---|---|---|---|")
    base = {(r["h"], r["threads"]): r["seconds"] for r in v["results"] if r["method"] == "openvdb"}
    for r in v["results"]:
        setting = (f"{r['setting']} (rate {r['rate']}, lattice {r['lattice_spacing']})"
                   if "setting" in r else "–")
        vs = base.get((r["h"], r["threads"]))
        page.add(f"| {r['method']} | {setting} | {r['h']} | {r['threads']} | {r['seconds']:.2f} | "
                 f"{r['steps']} | {r['final_volume']:.4f} | {r['final_sphericity']:.4f}"
                 f"{'' if r['reached'] else ' (not reached)'} | {'yes' if r['all_closed'] else '**no**'} | "
                 f"{r['size']} | {ratio(vs / r['seconds']) if vs else '–'} |")
    page.add("")


FIDELITY_TESTS = {
    "enright": "Enright's deformation (Enright, Fedkiw, Ferziger and Mitchell 2002): a sphere of "
               "radius 0.15 at (0.35, 0.35, 0.35) in the unit cube, stretched into a thin sheet "
               "by T/2 and brought back by T (period 3)",
    "zalesak": "Zalesak's slotted sphere turned once about the domain's centre by a solid-body "
               "rotation: the slot's sharp edges are what a level set rounds",
}


def fidelity_section(page, benches, jobs, manifest):
    """`ddmesh bench enright|zalesak`: ddmesh and OpenVDB's LevelSetAdvection in one run."""
    page.add("## Surfaces under deformation: Enright's and Zalesak's tests against OpenVDB\n")
    page.add("ddmesh (the scene's `velocity_field` motion, RK4, every object point advected) "
             "and OpenVDB's `tools::LevelSetAdvection` (WENO5, TVD-RK2) of the same field at "
             "the same voxel size h and the same frames, in one process. Volumes are shares of "
             "the exact shape's; distances, of the final surface from the exact initial shape, "
             "in units of h; 'most pieces' and 'fewest faces': over every frame (ddmesh "
             "only); 'stray': the share of T/2's faces outside its largest piece; crease: the "
             "99th percentile of the angle between neighbouring faces at T. The targets, and "
             "what was tried: [fidelity.md](../fidelity.md).\n")
    for name, b in benches:
        test = b["test"]
        page.add(f"### {test.capitalize()}: h {b['h']}, {b['frames']} frames\n")
        page.add(FIDELITY_TESTS.get(test, test) + ".\n")
        page.add(*provenance([jobs[name]], manifest))
        fidelity_table(page, b)
        page.add("")
        page.picture(f"data/{test}.png", f"{test}: ddmesh (above) and OpenVDB (below), at T/2 "
                     "(left) and T (right), each numbered with its frame")


def fidelity_table(page, b):
    """Each method's shape at T/2 and T of one test, and its time against OpenVDB's."""
    page.add("| method | threads | volume T/2 | volume T | rms (h) | max (h) | pieces at T | "
             "most pieces | fewest faces | stray T/2 | crease p99 | seconds | time vs openvdb |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    base = {r["threads"]: r["seconds"] for r in b["results"] if r["method"] == "openvdb"}
    for r in b["results"]:
        half, end = r["half"], r["end"]
        mine = r["method"] != "openvdb"
        vs = base.get(r["threads"])
        shape = lambda key, form: format(end[key], form) if end["faces"] else "–"  # noqa: E731
        page.add(f"| {r['method']} | {r['threads']} | {half['volume_share']:.2%} | "
                 f"{end['volume_share']:.2%} | {shape('rms_distance_h', '.2f')} | "
                 f"{shape('max_distance_h', '.2f')} | {end['pieces']} | "
                 f"{r['most_pieces'] if mine else '–'} | {r['least_piece_faces'] if mine else '–'} | "
                 f"{half['stray_face_share']:.3%} | {shape('crease_p99_deg', '.1f') + ('°' if end['faces'] else '')} | "
                 f"{r['seconds']:.2f} | {ratio(r['seconds'] / vs) if vs and mine else '–'} |")


def run_range(data, manifest, locator, threads):
    """The speedups of whole runs with `locator` over cgal's on `threads`, lowest to highest."""
    return ratio_range(run_speedups(data, manifest, locator, threads))


def summary_section(page, manifest, data):
    rel, ft, fc = data["relabel_torus"], data["frame_torus"], data["frame_cube_weathering"]
    t1, t2 = 1, max(r["threads"] for r in rel["results"])
    page.add("## Speedups against the Delaunay hierarchy, next to the thesis\n")
    page.add(f"| | thesis (2011, 4 cores) | ddmesh, {t1} thread | ddmesh, {t2} threads |",
             "|---|---|---|---|")
    page.add(f"| relabel, the literal compact grid (`grid`), torus {cells_text(rel['cells'])} cells | "
             f"{THESIS['relabel, serial']}x serial, {THESIS['relabel, 4 cores']}x on 4 cores | "
             f"{ratio(speed(rel, 'grid', t1))} | {ratio(speed(rel, 'grid', t2))} |")
    for name in dict.fromkeys(fastest(rel, t)["locator"] for t in (t1, t2)):
        page.add(f"| relabel, the fastest locator (`{name}`) | – | {ratio(speed(rel, name, t1))} | "
                 f"{ratio(speed(rel, name, t2))} |")
    for b, locator in ((ft, "region"), (ft, "grid"), (fc, "region")):
        page.add(f"| whole frame, `{locator}` pipeline vs T&J, {b['scene']} {cells_text(frame_cells(b))} cells | "
                 f"{THESIS['whole run, serial']}x serial, {THESIS['whole run, parallel']}x on 4 cores (whole runs) | "
                 f"{ratio(frame_ratio(b, locator, t1))} | {ratio(frame_ratio(b, locator, t2))} |")
    page.add(f"| whole run, `region` vs `cgal`, the thesis' scenes | {THESIS['whole run, serial']}x serial, "
             f"{THESIS['whole run, parallel']}x on 4 cores | {run_range(data, manifest, 'region', 1)} | "
             f"{run_range(data, manifest, 'region', 2)} |")
    page.add("", "Relabel: build plus queries, the same labels as `cgal` in every row (sections "
             "below); whole frames: every step, the resampling included; whole runs: every "
             "frame's steps but output, summed.\n")
