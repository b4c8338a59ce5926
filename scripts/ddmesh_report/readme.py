"""README's headline block: its figures from OUT/data (headline), and reading or replacing the
lines between its markers."""
import os
import textwrap

from .data import commit_text, cube_remesh_names, frame_cells, frame_ratio, remesh_summary, speed
from .errors import fail
from .page import cells_text, ratio, write_text
from .sections import THESIS, run_range

HEADLINE_BEGIN, HEADLINE_END = "<!-- report:headline -->", "<!-- /report:headline -->"


def headline(manifest, data, link):
    """The README's headline block (between the markers, exclusive)."""
    rel, ft, fc = data["relabel_torus"], data["frame_torus"], data["frame_cube_weathering"]
    big = remesh_summary(data[cube_remesh_names(data)[-1]])
    jobs = {j["name"]: j for j in manifest["jobs"]}
    size = manifest["size"]
    note = (": small meshes, single runs, a placeholder for the documented figures of size full"
            if size == "quick" else "")
    sp = lambda l, t: ratio(speed(rel, l, t))  # noqa: E731
    paragraphs = [
        f"Headline figures, size **{size}**{note}; from `{manifest['report_command']}` at commit "
        f"`{commit_text(manifest)}` on {manifest['date'][:10]}, {manifest['machine']['nproc']} "
        f"cores; every table and command: [{link}]({link}).",
        "",
        f"- Relabeling with `region` is **{sp('region', 1)} faster than CGAL's Delaunay hierarchy "
        f"on 1 thread and {sp('region', 2)} on 2** (`{jobs['relabel_torus']['command']}`, "
        f"{cells_text(rel['cells'])} cells, build + queries, the same labels); `grid+` "
        f"{sp('grid+', 1)} and {sp('grid+', 2)}, `walk` {sp('walk', 1)} and {sp('walk', 2)}, the "
        f"thesis' literal compact grid {sp('grid', 1)} and {sp('grid', 2)} (the thesis: "
        f"{THESIS['relabel, serial']}x serial).",
        f"- A whole frame of `ddmesh run`'s pipeline (local remesh, `region`, resampling included) "
        f"is **{ratio(frame_ratio(fc, 'region', 1))} faster than the Tychonievich & Jones pipeline "
        f"on 1 thread and {ratio(frame_ratio(fc, 'region', 2))} on 2** on `cube_weathering` "
        f"({cells_text(frame_cells(fc))} cells), and {ratio(frame_ratio(ft, 'region', 1))} and "
        f"{ratio(frame_ratio(ft, 'region', 2))} on the torus, whose jitter moves every point each "
        f"frame (`bench frame`; the thesis: {THESIS['whole run, serial']}x over whole runs).",
        f"- The local remesh of `cube_weathering` at {cells_text(big['cells'])} cells is "
        f"**{ratio(big['serial_s'] / big['local_s'])} faster than a serial rebuild** and keeps "
        f"{100 * big['kept']:.1f}% of the cells (`bench remesh`); whole runs of the thesis' scenes "
        f"are {run_range(data, manifest, 'region', 1)} faster with `region` than with `cgal` on 1 "
        f"thread, {run_range(data, manifest, 'region', 2)} on 2.",
    ]
    return wrap(paragraphs)


def wrap(paragraphs):
    """Lines of at most 95 columns; a bullet's following lines indented under its text."""
    lines = []
    for text in paragraphs:
        bullet = text.startswith("- ")
        lines += textwrap.wrap(text, 95, subsequent_indent="  " if bullet else "",
                               break_long_words=False, break_on_hyphens=False) or [""]
    return lines


def read_headline_block(path):
    """(text up to the block, its lines, the rest) of a README whose block is between marker
    lines; exit 2 without them."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        fail(f"{path}: {e}")
    begin, end = f"\n{HEADLINE_BEGIN}\n", f"\n{HEADLINE_END}\n"
    a = text.find(begin)
    b = text.find(end, a + 1)
    if a < 0 or b < 0:
        fail(f"{path}: no lines {HEADLINE_BEGIN} and {HEADLINE_END} around the headline")
    block = text[a + len(begin):b + 1]
    return text[:a + len(begin)], block.split("\n")[:-1], text[b + 1:]


def readme_link(out, readme):
    return os.path.relpath(os.path.join(out, "results.md"), os.path.dirname(os.path.abspath(readme)) or ".")


def write_headline(readme, manifest, data, out):
    """Replaces the block of the file readme with the headline of OUT's data."""
    before, _, after = read_headline_block(readme)
    block = headline(manifest, data, readme_link(out, os.path.abspath(readme)))
    write_text(readme, before + "".join(line + "\n" for line in block) + after)
