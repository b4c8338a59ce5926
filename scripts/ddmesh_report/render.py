"""results.md, its plots and README's headline block from OUT/data: written (render), or
compared with the files as they are (check: a figure edited by hand, a plot missing)."""
import os
import sys

from .data import commit_text, load_data, missing_jobs
from .errors import fail
from .page import write_text
from .readme import headline, read_headline_block, readme_link, write_headline
from .results import results_page


def render(out, readme):
    """Rewrites OUT's results.md and plots (and readme's block) from OUT/data."""
    manifest, data = load_data(out)
    missing = missing_jobs(manifest)
    if missing:
        fail(f"{out}/data: no data for {', '.join(missing)}")
    page = results_page(manifest, data, True, out)
    produced = set(page.images)
    for name in os.listdir(out):  # plots of an earlier report that this one does not make
        if name.endswith(".png") and name not in produced:
            os.remove(os.path.join(out, name))
    write_text(os.path.join(out, "results.md"), page.text())
    if readme:
        write_headline(readme, manifest, data, out)


def first_difference(name, actual, expected, first_line=1):
    """None when equal, else a message naming the first differing line (numbered from
    first_line)."""
    a, e = actual.split("\n"), expected.split("\n")
    for k in range(max(len(a), len(e))):
        x = a[k] if k < len(a) else "<end of file>"
        y = e[k] if k < len(e) else "<end of file>"
        if x != y:
            return f"{name}:{k + first_line} differs from a regeneration from the data:\n  found:       {x}\n  regenerated: {y}"
    return None


def check(out, readme):
    """Exit 1, naming each problem, unless results.md (and readme's block) are the regeneration
    of OUT/data and every plot it shows is there."""
    manifest, data = load_data(out)
    problems = []
    missing = missing_jobs(manifest)
    if missing:
        problems.append(f"{out}/data: no data for {', '.join(missing)} (a table of the report is missing)")
    else:
        problems += page_problems(out, manifest, data)
        if readme:
            problems += headline_problems(readme, out, manifest, data)
    if problems:
        for p in problems:
            print(f"report.py: check failed: {p}", file=sys.stderr)
        sys.exit(1)
    print(f"{out}: results.md{' and ' + readme + ' headline' if readme else ''} match a regeneration "
          f"from {len(manifest['jobs'])} data files (size {manifest['size']}, commit {commit_text(manifest)})")


def page_problems(out, manifest, data):
    """results.md's first line that differs from a regeneration, and every plot it lacks."""
    page = results_page(manifest, data, False, out)
    path = os.path.join(out, "results.md")
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        fail(f"{path}: {e}")
    problems = [d for d in [first_difference(path, text, page.text())] if d]
    problems += [f"{os.path.join(out, n)}: missing (the page shows it)" for n in page.images
                 if not os.path.exists(os.path.join(out, n))]
    return problems


def headline_problems(readme, out, manifest, data):
    """The first line of readme's headline block that differs from a regeneration."""
    before, block, _ = read_headline_block(readme)
    expected = headline(manifest, data, readme_link(out, os.path.abspath(readme)))
    return [d for d in [first_difference(f"{readme} (headline block)", "\n".join(block),
                                         "\n".join(expected), before.count("\n") + 1)] if d]
