#!/usr/bin/env python3
"""Compares the outputs of two chaingrasp binaries: reports and pictures, experiment folders.

Runs both binaries on every model and objective asked for (by default every shipped model under
`models/`, objectives first, quality and regions, seed 1) and prints each report that differs,
with the first differing paths; `analyze --json` reports are compared with timings removed and,
with `--svg`, the `analyze --svg` pictures byte for byte. With `--experiments`, each experiment
file is run by both binaries too: their rows (`results.jsonl`) and `summary.json` are compared
with timings removed, `experiment.json`, `results.csv` with its timing columns removed and
`summary.svg` exactly. Exits 1 when anything differs, 0 when all is identical.

Usage: scripts/compare_reports.py OLD_BINARY NEW_BINARY [--models FILE ...]
           [--objectives first quality regions] [--seeds 1 2 ...] [--verify N] [--svg]
           [--experiments FILE.yaml ...] [-- EXTRA_ARGS]
"""
import argparse
import csv
import glob
import io
import json
import os
import subprocess
import sys
import tempfile

# Keys whose values are wall-clock measurements, removed before comparing.
TIMING_KEYS = {"timings_ms", "synthesis_ms", "icr_ms", "median_synthesis_ms", "median_icr_ms"}


def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in TIMING_KEYS}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x


def diffs(a, b, path="", out=None, limit=5):
    out = [] if out is None else out
    if len(out) >= limit:
        return out
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            diffs(a.get(k), b.get(k), f"{path}.{k}", out, limit)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            diffs(x, y, f"{path}[{i}]", out, limit)
    elif a != b:
        out.append(f"{path or '.'}: {json.dumps(a)[:80]} != {json.dumps(b)[:80]}")
    return out


def report(binary, model, objective, seed, verify, extra, svg=False):
    with tempfile.TemporaryDirectory() as tmp:
        picture = os.path.join(tmp, "picture.svg")
        cmd = [binary, "analyze", model, "--quiet", "--objective", objective, "--seed", str(seed),
               "--json", "-"] + (["--verify", str(verify)] if verify else []) + (
                   ["--svg", picture] if svg else []) + extra
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode not in (0, 1):
            return {"exit": run.returncode, "stderr": run.stderr.strip()}
        out = strip(json.loads(run.stdout))
        if svg:
            with open(picture, encoding="utf-8") as f:
                out = {"report": out, "svg": f.read()}
        return out


def strip_csv(text):
    """A results CSV without its timing columns."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return rows
    keep = [i for i, h in enumerate(rows[0]) if h not in TIMING_KEYS]
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def experiment(binary, path):
    """What `experiment` writes for `path`, timings removed: one entry per file."""
    with tempfile.TemporaryDirectory() as out:
        run = subprocess.run([binary, "experiment", path, "--out", out, "--quiet", "--jobs", "1"],
                             capture_output=True, text=True)
        files = {"exit": run.returncode}
        for root, _, names in os.walk(out):
            for name in sorted(names):
                full = os.path.join(root, name)
                rel = os.path.relpath(full, out)
                with open(full, encoding="utf-8") as f:
                    text = f.read()
                if name.endswith(".jsonl"):
                    files[rel] = [strip(json.loads(l)) for l in text.splitlines() if l.strip()]
                elif name.endswith(".json"):
                    files[rel] = strip(json.loads(text))
                elif name.endswith(".csv"):
                    files[rel] = strip_csv(text)
                else:
                    files[rel] = text
        return files


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--models", nargs="+",
                    default=sorted(glob.glob(os.path.join(here, "..", "models", "*.urdf"))))
    ap.add_argument("--objectives", nargs="+", default=["first", "quality", "regions"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[1])
    ap.add_argument("--verify", type=int, default=0)
    ap.add_argument("--svg", action="store_true", help="also compare the analyze pictures")
    ap.add_argument("--experiments", nargs="*", default=[],
                    help="experiment files to run with both binaries and compare")
    # argparse gives a trailing positional nothing once the first positionals are read, so the
    # analyze arguments after `--` are split off by hand.
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    a = ap.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    a.extra = extra
    differing = 0
    total = 0
    for model in a.models:
        for objective in a.objectives:
            for seed in a.seeds:
                total += 1
                old = report(a.old, model, objective, seed, a.verify, a.extra, a.svg)
                new = report(a.new, model, objective, seed, a.verify, a.extra, a.svg)
                name = f"{os.path.basename(model)} --objective {objective} --seed {seed}"
                if old == new:
                    print(f"same     {name}")
                else:
                    differing += 1
                    print(f"DIFFERS  {name}")
                    for line in diffs(old, new):
                        print(f"    {line}")
    print(f"{total - differing} of {total} reports identical apart from timings")
    bad = differing
    for path in a.experiments:
        old, new = experiment(a.old, path), experiment(a.new, path)
        name = f"experiment {os.path.basename(path)}"
        if old == new:
            print(f"same     {name} ({', '.join(k for k in sorted(old) if k != 'exit')})")
        else:
            bad += 1
            print(f"DIFFERS  {name}")
            for line in diffs(old, new):
                print(f"    {line}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
