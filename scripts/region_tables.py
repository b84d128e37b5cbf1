#!/usr/bin/env python3
"""The region search's tables in BENCHMARKS.md ("Near-optimal regions by default"), rerun.

    python3 scripts/region_tables.py spread  [MODEL ...]   # seeds 1-10, default run and at seed 1's floor
    python3 scripts/region_tables.py anytime [MODEL ...]   # default vs 30x the candidates, seeds 1-5
    python3 scripts/region_tables.py floor   [MODEL ...]   # the default floor and weakest region, seeds 1-10
    python3 scripts/region_tables.py verify  [MODEL ...]   # --verify 1000 at seed 1: violations
    python3 scripts/region_tables.py paper   [MODEL ...]   # Algorithm 1 as the paper runs it, seeds 0-9

Runs the release binary (`cargo build --release -p chaingrasp-cli` first) on models/*.urdf (or
the models named) and prints Markdown rows. Weakest regions are shares of their body's boundary,
in %. `--jobs N` runs N analyses at once (default 2).
"""
import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "chaingrasp")


def analyze(model, *args):
    """The report of `chaingrasp analyze MODEL ARGS --json`, and the user CPU seconds it took."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "r.json")
        t0 = os.times()
        subprocess.run([BIN, "analyze", model, "--quiet", "--json", out, *args],
                       check=True, stdout=subprocess.DEVNULL)
        t1 = os.times()
        with open(out) as f:
            report = json.load(f)
    return report, t1.children_user - t0.children_user


def weakest(report):
    """The weakest region's share in %, 0 for a single point, None without regions."""
    s = report["objective"].get("search")
    if s is not None and s.get("weakest_fraction") is not None:
        return 100.0 * s["weakest_fraction"]
    fr = [r["boundary_fraction"] for r in report.get("icrs", {}).get("regions", [])]
    return 100.0 * min(fr) if fr else None


def fmt(x):
    return "—" if x is None else f"{x:.2f}"


def models(names):
    if names:
        return names
    d = os.path.join(ROOT, "models")
    return sorted(os.path.join("models", f) for f in os.listdir(d) if f.endswith(".urdf")
                  and f != "folding-ruler-10.urdf")


def spread(names, pool):
    print("| model | floor Q0 (seed 1) | default, seeds 1–10 | min ÷ max | at Q0, seeds 1–10 | min ÷ max |")
    print("|---|---:|---|---:|---|---:|")
    for m in models(names):
        runs = list(pool.map(lambda s: analyze(m, "--seed", str(s))[0], range(1, 11)))
        q0 = runs[0]["objective"]["floor"]
        fixed = list(pool.map(
            lambda s: analyze(m, "--seed", str(s), "--min-quality", repr(q0))[0], range(1, 11)))
        row = [os.path.basename(m)[:-5], f"{q0:.5f}"]
        for rs in (runs, fixed):
            w = [weakest(r) or 0.0 for r in rs]
            row += [" ".join(fmt(x) for x in w), f"{min(w) / max(w):.2f}" if max(w) > 0 else "—"]
        print("| " + " | ".join(row) + " |", flush=True)


def floor(names, pool):
    """The default run at seeds 1-10: its floor (median, smallest and largest), where the floor
    came from, the weakest region at every seed, their mean and minimum, the seed spread
    (smallest / largest weakest region; 1 when every seed gives the same) and the mean user CPU
    seconds of a run."""
    print("| model | floor source | floor, median of seeds 1–10 | smallest–largest | "
          "weakest, seeds 1–10 | mean | min | spread | CPU s |")
    print("|---|---|---:|---|---|---:|---:|---:|---:|")
    for m in models(names):
        timed = list(pool.map(lambda s: analyze(m, "--seed", str(s)), range(1, 11)))
        runs = [r for r, _ in timed]
        cpu = sum(c for _, c in timed) / len(timed)
        floors = sorted(r["objective"]["floor"] for r in runs)
        w = [weakest(r) or 0.0 for r in runs]
        o = runs[0]["objective"]
        # `floor_base` says what a ratio multiplies; builds before it had only Algorithm 1's Q.
        source = o["floor_source"] + (f" × {o.get('floor_base', 'algorithm1')}"
                                      if o["floor_source"] == "ratio" else "")
        med = (floors[4] + floors[5]) / 2
        sp = f"{min(w) / max(w):.2f}" if max(w) > 0 else "—"
        print(f"| {os.path.basename(m)[:-5]} | {source} | {med:.5f} | "
              f"{floors[0]:.5f}–{floors[-1]:.5f} | {' '.join(fmt(x) for x in w)} | "
              f"{fmt(sum(w) / len(w))} | {fmt(min(w))} | {sp} | {cpu:.2f} |", flush=True)


def verify(names, pool):
    """`--verify 1000` at seed 1: the samples drawn from the regions and how many fell below the
    floor."""
    print("| model | floor | samples | violations |")
    print("|---|---:|---:|---:|")
    rows = pool.map(lambda m: (m, analyze(m, "--seed", "1", "--verify", "1000")[0]), models(names))
    for m, r in rows:
        v = r.get("verification") or {}
        print(f"| {os.path.basename(m)[:-5]} | {r['objective']['floor']:.5f} | "
              f"{v.get('samples', '—')} | {v.get('violations', '—')} |", flush=True)


def paper(names, pool):
    """Algorithm 1 as the paper runs it (`--objective first --covered allow --finger-width 0`) at
    seeds 0-9: the report's synthesis time (the fastest of `--repeat` runs a seed; the median over
    the seeds, and the largest), the iterations at every seed, the median Q, and a digest of the
    ten grasps, so that two builds' tables show at a glance where Algorithm 1 went another way."""
    import hashlib
    print("| model | synthesis ms, median (max) | iterations, seeds 0–9 | median Q | grasps |")
    print("|---|---:|---|---:|---|")
    args = ["--objective", "first", "--covered", "allow", "--finger-width", "0"]
    for m in models(names):
        runs = []
        for s in range(0, 10):
            reps = list(pool.map(lambda _: analyze(m, "--seed", str(s), *args)[0], range(REPEAT)))
            fastest = min(reps, key=lambda r: r["timings_ms"]["synthesis"])
            runs.append(fastest)
        ms = sorted(r["timings_ms"]["synthesis"] for r in runs)
        its = [r["grasp"]["iterations"] for r in runs]
        qs = sorted(r["grasp"]["quality"] for r in runs)
        grasps = json.dumps([[(c["body"], c["index"]) for c in r["grasp"]["contacts"]]
                             for r in runs])
        digest = hashlib.sha256(grasps.encode()).hexdigest()[:10]
        print(f"| {os.path.basename(m)[:-5]} | {(ms[4] + ms[5]) / 2:.3f} ({ms[-1]:.3f}) | "
              f"{' '.join(map(str, its))} | {(qs[4] + qs[5]) / 2:.5f} | {digest} |", flush=True)


def anytime(names, pool):
    print("| model | default (seed 1) | 30× the candidates, seeds 1–5 | best of them | default ÷ best | CPU s (default, 30×) |")
    print("|---|---:|---|---:|---:|---|")
    for m in models(names):
        base, cpu = analyze(m, "--seed", "1")
        q0 = base["objective"]["floor"]
        n = base["objective"]["search"]["budget"]
        big = list(pool.map(lambda s: analyze(m, "--seed", str(s), "--min-quality", repr(q0),
                                              "--candidates", str(30 * n)), range(1, 6)))
        w0 = weakest(base) or 0.0
        ws = [weakest(r) or 0.0 for r, _ in big]
        best = max(ws)
        cpus = sum(c for _, c in big) / len(big)
        ratio = f"{w0 / best:.2f}" if best > 0 else "—"
        print(f"| {os.path.basename(m)[:-5]} | {fmt(w0)} | {' '.join(fmt(x) for x in ws)} | "
              f"{fmt(best)} | {ratio} | {cpu:.2f}, {cpus:.1f} |", flush=True)


# Runs a seed of the `paper` table, the fastest kept.
REPEAT = 1


def main():
    global BIN, REPEAT
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("table", choices=["spread", "anytime", "floor", "verify", "paper"])
    p.add_argument("models", nargs="*")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--bin", default=BIN, help="the chaingrasp binary (default: the release build)")
    p.add_argument("--repeat", type=int, default=1,
                   help="paper: runs a seed, the fastest synthesis time kept (default 1)")
    a = p.parse_intermixed_args()
    BIN = os.path.abspath(a.bin)
    REPEAT = max(1, a.repeat)
    if not os.path.exists(BIN):
        sys.exit(f"{BIN}: build it first with cargo build --release -p chaingrasp-cli")
    os.chdir(ROOT)
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        {"spread": spread, "anytime": anytime, "floor": floor, "verify": verify,
         "paper": paper}[a.table](a.models, pool)


if __name__ == "__main__":
    main()
