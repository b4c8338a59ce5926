# scripts/report.py: the committed results page is the regeneration of its data, and a figure
# edited by hand in it or in README's headline block is detected.
import importlib.util
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("DDMESH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
REPORT = SOURCE_DIR / "scripts" / "report.py"
RESULTS = SOURCE_DIR / "docs" / "results"


def report(*args, cwd=None):
    return subprocess.run([sys.executable, str(REPORT), *map(str, args)], capture_output=True,
                          text=True, cwd=cwd)


@pytest.fixture
def copy(tmp_path):
    """README.md and docs/results copied into tmp_path (the headline's link stays the same)."""
    shutil.copy(SOURCE_DIR / "README.md", tmp_path / "README.md")
    shutil.copytree(RESULTS, tmp_path / "docs" / "results")
    return tmp_path


def edit_first_figure(path, pattern):
    """Changes the last digit of the first figure matching pattern (a regex with one group)
    in path; returns the 1-based number of the edited line."""
    lines = path.read_text().split("\n")
    for k, line in enumerate(lines):
        m = re.search(pattern, line)
        if m:
            figure = m.group(1)
            edited = figure[:-1] + str((int(figure[-1]) + 1) % 10)
            lines[k] = line[:m.start(1)] + edited + line[m.end(1):]
            path.write_text("\n".join(lines))
            return k + 1
    raise AssertionError(f"no {pattern} in {path}")


def test_the_committed_page_and_headline_are_the_regeneration_of_their_data():
    r = report("--check", RESULTS, "--readme", SOURCE_DIR / "README.md")
    assert r.returncode == 0, r.stderr
    assert "match a regeneration" in r.stdout


def test_the_committed_page_states_its_size_commit_and_every_command():
    manifest = json.loads((RESULTS / "data" / "manifest.json").read_text())
    page = (RESULTS / "results.md").read_text()
    assert f"Size **{manifest['size']}**" in page
    assert re.fullmatch(r"[0-9a-f]{7,}", manifest["commit"])
    for job in manifest["jobs"]:
        assert (RESULTS / "data" / job["file"]).exists(), job["file"]
        assert f"`{job['command']}`" in page, job["command"]


def test_a_figure_edited_by_hand_in_the_page_is_detected(copy):
    page = copy / "docs" / "results" / "results.md"
    line = edit_first_figure(page, r"^\| region \| 1 \| [^|]+ \| [^|]+ \| ([0-9.]+) \|")
    r = report("--check", copy / "docs" / "results")
    assert r.returncode == 1, r.stdout + r.stderr
    assert f"results.md:{line} differs" in r.stderr, r.stderr


def test_a_figure_edited_by_hand_in_the_readme_headline_is_detected(copy):
    r = report("--check", copy / "docs" / "results", "--readme", copy / "README.md")
    assert r.returncode == 0, r.stderr  # the copy as committed
    line = edit_first_figure(copy / "README.md", r"\*\*([0-9.]+)x faster")
    r = report("--check", copy / "docs" / "results", "--readme", copy / "README.md")
    assert r.returncode == 1, r.stdout + r.stderr
    assert f"README.md (headline block):{line} differs" in r.stderr, r.stderr


def test_a_missing_plot_or_table_data_is_detected(copy):
    out = copy / "docs" / "results"
    png = next(out.glob("*.png"))
    png.unlink()
    r = report("--check", out)
    assert r.returncode == 1 and f"{png.name}: missing" in r.stderr, r.stderr
    manifest = json.loads((out / "data" / "manifest.json").read_text())
    dropped = manifest["jobs"].pop(0)
    (out / "data" / "manifest.json").write_text(json.dumps(manifest))
    r = report("--check", out)
    assert r.returncode == 1 and f"no data for {dropped['name']}" in r.stderr, r.stderr


def test_bad_input_is_refused_with_exit_code_2(tmp_path):
    r = report("--check", tmp_path)
    assert r.returncode == 2 and "manifest.json" in r.stderr, r.stderr
    (tmp_path / "notes.txt").write_text("not a report")
    r = report("--all", tmp_path, "--size", "quick", "--ddmesh", "/bin/true")
    assert r.returncode == 2 and "not a report folder" in r.stderr, r.stderr
    assert sorted(os.listdir(tmp_path)) == ["notes.txt"]
    r = report("--all", tmp_path / "new", "--ddmesh", "/bin/true")
    assert r.returncode == 2 and "--size" in r.stderr, r.stderr
    readme = tmp_path / "README.md"
    readme.write_text("# no headline block\n")
    r = report("--check", RESULTS, "--readme", readme)
    assert r.returncode == 2 and "report:headline" in r.stderr, r.stderr


@pytest.mark.skipif(shutil.which("ninja") is None, reason="ninja is not installed")
def test_a_program_older_than_its_sources_is_built_before_measuring(tmp_path):
    # A Ninja build folder whose "ddmesh" is made from `source`; the program it makes says
    # which source it was built from, and fails, so that nothing is measured.
    build = tmp_path / "build"
    build.mkdir()
    (build / "build.ninja").write_text(
        "rule program\n  command = printf '#!/bin/sh\\necho built from %s; exit 1\\n' "
        "\"$$(cat $in)\" > $out && chmod +x $out\nbuild ddmesh: program source\n")
    source = build / "source"
    source.write_text("version-1")
    subprocess.run(["ninja", "-C", build, "ddmesh"], check=True, capture_output=True)
    source.write_text("version-2")
    later = (build / "ddmesh").stat().st_mtime + 100
    os.utime(source, (later, later))  # the sources changed after the build
    r = report("--all", tmp_path / "out", "--size", "quick", "--ddmesh", build / "ddmesh")
    assert r.returncode == 1 and "built from version-2" in r.stderr, r.stderr
    assert not (tmp_path / "out" / "results.md").exists()


def test_the_dry_run_lists_every_command_of_the_full_size_and_runs_nothing(tmp_path):
    r = report("--all", tmp_path / "out", "--size", "full", "--dry-run", "--ddmesh", "/bin/true")
    assert r.returncode == 0, r.stderr
    commands = [line for line in r.stdout.splitlines() if not line.startswith("#")]
    assert "ddmesh bench relabel --scene torus --cells 3000000 --repeat 3 --threads 1,2 " \
           "--json data/relabel_torus.json" in commands
    for cells in (300000, 1000000, 3000000, 10000000):
        assert any(f"bench remesh --scene cube_weathering --cells {cells} " in c for c in commands)
    assert sum(c.startswith("ddmesh run two_") for c in commands) == 12
    assert not (tmp_path / "out").exists()


@pytest.mark.skipif(importlib.util.find_spec("matplotlib") is None,
                    reason="python3-matplotlib is not installed (scripts/setup.sh --data)")
def test_render_rewrites_the_same_page_and_every_plot(copy):
    out = copy / "docs" / "results"
    for png in out.glob("*.png"):
        png.unlink()
    (out / "stale.png").write_bytes(b"a plot of an earlier report")
    r = report("--render", out)
    assert r.returncode == 0, r.stderr
    assert (out / "results.md").read_text() == (RESULTS / "results.md").read_text()
    assert sorted(p.name for p in out.glob("*.png")) == sorted(p.name for p in RESULTS.glob("*.png"))
    assert report("--check", out).returncode == 0
