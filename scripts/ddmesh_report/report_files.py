"""--out: a report.md and plots of the files given (bench relabel and bench frame JSON, run
folders), as before --all."""
import os

from .data import load_bench_files, load_run_folders
from .errors import fail
from .page import Page, write_text
from .sections import bench_section, frame_section, run_section, whole_runs_section


def report_files(args):
    """Every section the files given have data for, into DIR/report.md."""
    if not args.bench and not args.frame and not args.run:
        fail("nothing to report: give --bench files, --frame files and/or --run folders")
    benches = load_bench_files(args.bench, "cells", "bench relabel")
    frames = load_bench_files(args.frame, "peak_rss_bytes", "bench frame")
    runs = load_run_folders(args.run)
    os.makedirs(args.out, exist_ok=True)
    page = Page(args.out, True)
    page.add("# ddmesh report\n")
    if benches:
        bench_section(page, benches)
    if frames:
        frame_section(page, frames)
    if runs:
        whole_runs_section(page, [(info, rows) for _, info, rows in runs])
        run_section(page, [(os.path.basename(os.path.normpath(d)), info, rows)
                           for d, info, rows in runs])
    write_text(os.path.join(args.out, "report.md"), page.text())
    print(f"wrote {os.path.join(args.out, 'report.md')}")
