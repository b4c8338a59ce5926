#!/usr/bin/python3
"""The thesis' figures from ddmesh's own measurements: plots (PNG) and Markdown.

  scripts/report.py --all OUT --size quick|full [--ddmesh build/ddmesh] [--readme README.md]
                    [--dry-run]
  scripts/report.py --check OUT [--readme README.md]
  scripts/report.py --render OUT [--readme README.md]
  scripts/report.py --out DIR [--bench FILE ...] [--frame FILE ...] [--run RUNDIR ...]

--all     runs, through ddmesh (--ddmesh, default build/ddmesh), the benchmarks and the
          thesis' experiments at a stated size (quick: about 100 k cells, 2 frames, no
          repeats, a few minutes at most; full: the docs' size, about 3 M cells, medians of
          3), and writes into OUT: data/*.json (every JSON it measured, and data/manifest.json:
          the commit, the date, the machine, the size, each command and its file), the plots
          and results.md, each of whose tables names the command, commit and date that made
          it. ddmesh_vs_openvdb, next to ddmesh, is run when it was built. Programs in a Ninja
          build folder are first brought up to date with the sources (ninja -C FOLDER NAME),
          so that what is measured is the commit the manifest names. --readme FILE: the
          block between <!-- report:headline --> and <!-- /report:headline --> in FILE gets
          the headline figures. --dry-run prints the commands and runs nothing.
--check   regenerates results.md (and FILE's headline block, with --readme) from OUT/data and
          exits 1, naming the first line that differs, when the Markdown is not exactly the
          regeneration (a figure edited by hand), or when a table's data or a plot is
          missing; 0 when it is.
--render  rewrites OUT's results.md, plots (and FILE's block) from OUT/data, measuring nothing.
--out     a report.md and plots of the files given (as before --all): --bench, JSON of
          `ddmesh bench relabel --json` (a speedup table next to the thesis' numbers, relabel
          time per locator, and relabel time against cells over files of one scene); --frame,
          of `ddmesh bench frame --json` (the relabel step and the rest of the frame against
          cells); --run, folders of `ddmesh run` (step times, volume, sphericity, points,
          sampling density, surface pieces over the frames; the whole run per locator).
The Markdown depends only on the JSON it reads (the dates are the manifest's). Uses Debian's
python3-matplotlib for the plots (scripts/setup.sh --data installs it); --check needs none.
Exit codes: 0 success, 1 a check that failed or a command that failed, 2 bad input.
"""
import argparse
import os
import sys

# The modules are in ddmesh_report beside this file, however it is started (from any folder, or
# loaded by path); compiled modules are not written there, to leave the checkout as it was.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.dont_write_bytecode = True

from ddmesh_report.errors import fail  # noqa: E402
from ddmesh_report.plan import SIZES  # noqa: E402
from ddmesh_report.render import check, render  # noqa: E402
from ddmesh_report.report_files import report_files  # noqa: E402
from ddmesh_report.runner import run_all  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--all", metavar="OUT", help="measure everything into OUT")
    mode.add_argument("--check", metavar="OUT", help="compare OUT's Markdown with a regeneration")
    mode.add_argument("--render", metavar="OUT", help="rewrite OUT's Markdown and plots from OUT/data")
    mode.add_argument("--out", metavar="DIR", help="a report.md of the files given")
    parser.add_argument("--size", choices=sorted(SIZES), help="with --all: quick or full")
    parser.add_argument("--ddmesh", default="build/ddmesh", help="with --all: the ddmesh executable")
    parser.add_argument("--dry-run", action="store_true", help="with --all: print the commands only")
    parser.add_argument("--readme", help="the Markdown file with the headline block (README.md)")
    parser.add_argument("--bench", nargs="*", default=[])
    parser.add_argument("--frame", nargs="*", default=[])
    parser.add_argument("--run", nargs="*", default=[])
    args = parser.parse_args()
    if args.all is not None:
        if not args.size:
            fail("--all needs --size quick or --size full")
        run_all(args)
    elif args.check is not None:
        check(args.check, args.readme)
    elif args.render is not None:
        render(args.render, args.readme)
    else:
        report_files(args)


if __name__ == "__main__":
    main()
