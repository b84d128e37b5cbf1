#!/usr/bin/env python3
"""Compares the `analyze --json` reports of two chaingrasp binaries, timings removed.

Runs both binaries on every model and objective asked for (by default every shipped model under
`models/`, objectives first, quality and regions, seed 1) and prints each report that differs,
with the first differing paths. Exits 1 when any report differs, 0 when all are identical.

Usage: scripts/compare_reports.py OLD_BINARY NEW_BINARY [--models FILE ...]
           [--objectives first quality regions] [--seeds 1 2 ...] [--verify N] [-- EXTRA_ARGS]
"""
import argparse
import glob
import json
import os
import subprocess
import sys

# Keys whose values are wall-clock measurements, removed before comparing.
TIMING_KEYS = {"timings_ms"}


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


def report(binary, model, objective, seed, verify, extra):
    cmd = [binary, "analyze", model, "--quiet", "--objective", objective, "--seed", str(seed),
           "--json", "-"] + (["--verify", str(verify)] if verify else []) + extra
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode not in (0, 1):
        return {"exit": run.returncode, "stderr": run.stderr.strip()}
    return strip(json.loads(run.stdout))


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
    ap.add_argument("extra", nargs="*", help="further analyze arguments (after --)")
    a = ap.parse_args()
    differing = 0
    total = 0
    for model in a.models:
        for objective in a.objectives:
            for seed in a.seeds:
                total += 1
                old = report(a.old, model, objective, seed, a.verify, a.extra)
                new = report(a.new, model, objective, seed, a.verify, a.extra)
                name = f"{os.path.basename(model)} --objective {objective} --seed {seed}"
                if old == new:
                    print(f"same     {name}")
                else:
                    differing += 1
                    print(f"DIFFERS  {name}")
                    for line in diffs(old, new):
                        print(f"    {line}")
    print(f"{total - differing} of {total} reports identical apart from timings")
    return 1 if differing else 0


if __name__ == "__main__":
    sys.exit(main())
