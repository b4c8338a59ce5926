"""Running the plan of --all: bringing the programs up to date, each job in a staging folder,
the manifest (commit, machine, every command), then OUT/data and the page from what was measured."""
import datetime
import json
import os
import shlex
import shutil
import subprocess
import sys
import time

from .data import read_metrics
from .errors import fail
from .plan import plan
from .readme import read_headline_block
from .render import render

# The checkout: this file is scripts/ddmesh_report/runner.py in it.
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def git_state(out):
    """(short commit, dirty): dirty when a tracked file other than Markdown and OUT's differs
    from the commit (what was measured is then not quite the commit)."""
    def git(*args):
        return subprocess.run(["git", "-C", REPO, *args], capture_output=True, text=True,
                              check=True).stdout

    try:
        commit = git("rev-parse", "--short", "HEAD").strip()
        changed = [line[3:] for line in git("status", "--porcelain", "--untracked-files=no").splitlines()]
    except (OSError, subprocess.CalledProcessError):
        return "unknown", True  # not a git checkout: the page says so
    ours = os.path.relpath(os.path.abspath(out), REPO) + "/"
    return commit, any(not path.endswith(".md") and not path.startswith(ours) for path in changed)


def build_programs(programs):
    """Brings each program that lives in a Ninja build folder (build.ninja beside it) up to date
    with the sources (`ninja -C FOLDER NAME`, nothing to do when it is), so that what is
    measured is what the manifest's commit and dirty flag name."""
    for path in programs:
        folder, name = os.path.dirname(path), os.path.basename(path)
        if not os.path.exists(os.path.join(folder, "build.ninja")) or not shutil.which("ninja"):
            continue
        r = subprocess.run(["ninja", "-C", folder, name], capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout + r.stderr, file=sys.stderr)
            fail(f"{path}: its build failed (ninja -C {folder} {name}): nothing measured", 1)


def machine():
    cpu, memory, system = "unknown", None, "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
        with open("/proc/meminfo") as f:
            kib = next(int(line.split()[1]) for line in f if line.startswith("MemTotal"))
            memory = round(kib / 2 ** 20, 1)
        with open("/etc/os-release") as f:
            system = next((line.split("=", 1)[1].strip().strip('"') for line in f
                           if line.startswith("PRETTY_NAME=")), system)
    except (OSError, StopIteration, ValueError):
        pass
    return {"nproc": os.cpu_count(), "cpu": cpu, "memory_gib": memory, "os": system}


def display(job):
    return shlex.join([job["program"]] + job["args"])


def now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def run_all(args):
    """Runs every job of the plan in OUT/.report-staging; only when all succeed is OUT/data
    replaced by what they wrote, and the page (and README's block) rendered from it."""
    ddmesh = os.path.abspath(args.ddmesh)
    programs = {"ddmesh": ddmesh, "ddmesh_vs_openvdb": os.path.join(os.path.dirname(ddmesh), "ddmesh_vs_openvdb")}
    jobs = plan(args.size, os.access(programs["ddmesh_vs_openvdb"], os.X_OK))
    if args.dry_run:
        print_commands(args, jobs, ddmesh)
        return
    build_programs([programs[p] for p in dict.fromkeys(j["program"] for j in jobs)])
    if not os.access(ddmesh, os.X_OK):
        fail(f"{args.ddmesh}: no ddmesh executable there (build it, or give --ddmesh PATH)")
    if args.readme:
        read_headline_block(args.readme)  # refuse a README without the block before measuring
    out = args.all
    if os.path.isdir(out) and os.listdir(out) and not os.path.exists(os.path.join(out, "data", "manifest.json")):
        fail(f"{out}: not empty and not a report folder (no data/manifest.json): refused")
    commit, dirty = git_state(out)
    stage = os.path.join(out, ".report-staging")
    shutil.rmtree(stage, ignore_errors=True)
    os.makedirs(os.path.join(stage, "data"))
    manifest = {"generator": "scripts/report.py", "report_command": f"scripts/report.py --all {out} --size {args.size}",
                "size": args.size, "commit": commit, "dirty": dirty, "date": now(),
                "machine": machine(), "jobs": []}
    start = time.monotonic()
    for k, j in enumerate(jobs):
        print(f"[{k + 1}/{len(jobs)}] {display(j)}", flush=True)
        manifest["jobs"].append(run_job(j, programs, stage, out))
    manifest["seconds"] = round(time.monotonic() - start, 1)
    publish(stage, out, manifest)
    render(out, args.readme)
    print(f"measured in {manifest['seconds']:.0f} s; wrote {os.path.join(out, 'results.md')}")


def print_commands(args, jobs, ddmesh):
    """--dry-run: the commands of the plan, one a line, under a comment line."""
    print(f"# scripts/report.py --all {args.all} --size {args.size}: {len(jobs)} commands, "
          f"run in a staging folder under {args.all} (ddmesh: {ddmesh})")
    for j in jobs:
        print(display(j))


def run_job(j, programs, stage, out):
    """Runs job j in the staging folder (exit 1 when it fails); its entry in the manifest."""
    t0, started = time.monotonic(), now()
    r = subprocess.run([programs[j["program"]]] + j["args"], cwd=stage, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        print(r.stdout, file=sys.stderr)
        fail(f"`{display(j)}` exited with {r.returncode}; nothing written to {out} (what was "
             f"measured is kept in {stage}, removed by the next --all)", 1)
    if j["kind"] in ("run", "sphericity"):
        pack_run(j, stage)
    return {"name": j["name"], "kind": j["kind"], "command": display(j),
            "file": j["name"] + ".json", "started": started,
            "seconds": round(time.monotonic() - t0, 2)}


def pack_run(j, stage):
    """The folder of a run becomes its data file (run.json and metrics.jsonl as `run` and
    `metrics`), and is removed."""
    folder = os.path.join(stage, j["args"][j["args"].index("--out") + 1])
    rows = read_metrics(os.path.join(folder, "metrics.jsonl"))
    with open(os.path.join(folder, "run.json")) as f:
        info = json.load(f)
    with open(os.path.join(stage, "data", j["name"] + ".json"), "w") as f:
        json.dump({"run": info, "metrics": rows}, f, separators=(",", ":"))
    shutil.rmtree(folder)


def publish(stage, out, manifest):
    """Writes the manifest, and replaces OUT/data with the staging folder's."""
    with open(os.path.join(stage, "data", "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=2)
        f.write("\n")
    shutil.rmtree(os.path.join(stage, "runs"), ignore_errors=True)
    shutil.rmtree(os.path.join(out, "data"), ignore_errors=True)
    os.replace(os.path.join(stage, "data"), os.path.join(out, "data"))
    os.rmdir(stage)
