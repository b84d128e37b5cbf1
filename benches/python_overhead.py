"""What the Python package costs on top of the Rust library, and `check` against scipy.

1. `chaingrasp.analyze` on the paper-like models (models/paper-*.urdf), timed from Python, against
   the library's own clock for the same call (`Analysis.timings["total"]`, measured inside Rust
   around the whole pipeline): the difference is the binding's overhead (argument checks,
   releasing and retaking the interpreter, the result object). Also timed with the results read
   (quality, contacts, regions with their arrays), which builds the report once.
2. A thousand `chaingrasp.check` calls (hull and LP, report) against the same loop over
   `scipy.spatial.ConvexHull` on the same grasps' wrenches (hull only), in the same process.

Run in a virtual environment with the package and scipy (not a dependency of the package):

    python3 -m venv /tmp/bench && /tmp/bench/bin/pip install . scipy
    /tmp/bench/bin/python benches/python_overhead.py [--repeat 300] [--checks 1000]
"""

import argparse
import platform
import statistics
import time
from pathlib import Path

import numpy as np

import chaingrasp

REPO = Path(__file__).resolve().parents[1]
MODELS = sorted((REPO / "models").glob("paper-*.urdf"))


def overhead(repeat):
    print(f"analyze, default options, medians over {repeat} calls each (times in ms)")
    print(
        f"{'model':<15} {'library':>9} {'Python call':>12} {'overhead':>9}"
        f" {'call + results':>15} {'overhead':>9}"
    )
    for path in MODELS:
        m = chaingrasp.load(path)
        for _ in range(20):
            chaingrasp.analyze(m)
        lib, call, full = [], [], []
        for _ in range(repeat):
            t = time.perf_counter()
            a = chaingrasp.analyze(m)
            call.append((time.perf_counter() - t) * 1e3)
            lib.append(a.timings["total"])
            t = time.perf_counter()
            a = chaingrasp.analyze(m)
            _ = (a.quality, a.min_quality, [c.point for c in a.contacts])
            _ = [(r.indices, r.points) for r in a.regions]
            full.append((time.perf_counter() - t) * 1e3)
        lib_ms, call_ms, full_ms = (statistics.median(x) for x in (lib, call, full))
        print(
            f"{path.stem:<15} {lib_ms:9.3f} {call_ms:12.3f} {100 * (call_ms / lib_ms - 1):8.1f}%"
            f" {full_ms:15.3f} {100 * (full_ms / lib_ms - 1):8.1f}%"
        )


def checks(n):
    try:
        from scipy.spatial import ConvexHull, QhullError
    except ImportError:
        print("\n(check against scipy skipped: pip install scipy)")
        return
    print(f"\n{n} grasps drawn at random (the analysis's contact bodies), mu = 0.5")
    print(
        f"{'model':<15} {'check() loop':>13} {'per call':>10} {'scipy hull loop':>16}"
        f" {'per call':>10} {'ratio':>7}"
    )
    rng = np.random.default_rng(1)
    for path in MODELS:
        m = chaingrasp.load(path)
        bodies = [c.body for c in chaingrasp.analyze(m).contacts]
        sizes = {b: len(m.boundary(b)[0]) for b in m.bodies}
        grasps = [[f"{b}:{rng.integers(sizes[b])}" for b in bodies] for _ in range(n)]
        wrenches = [chaingrasp.check(m, g).wrenches for g in grasps]  # untimed
        t = time.perf_counter()
        ours = [chaingrasp.check(m, g).hull_quality for g in grasps]
        ours_s = time.perf_counter() - t
        t = time.perf_counter()
        theirs = []
        for w in wrenches:
            try:
                theirs.append(-ConvexHull(w).equations[:, -1].max())
            except QhullError:
                theirs.append(None)  # a flat hull
        theirs_s = time.perf_counter() - t
        both = [(a, b) for a, b in zip(ours, theirs) if a is not None and b is not None]
        worst = max(abs(a - b) for a, b in both)
        print(
            f"{path.stem:<15} {ours_s * 1e3:10.1f} ms {ours_s / n * 1e6:7.1f} µs"
            f" {theirs_s * 1e3:13.1f} ms {theirs_s / n * 1e6:7.1f} µs {ours_s / theirs_s:6.2f}x"
            f"   (Q agrees to {worst:.1e} on {len(both)} hulls)"
        )


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=300)
    p.add_argument("--checks", type=int, default=1000)
    a = p.parse_args()
    print(f"chaingrasp {chaingrasp.__version__}, Python {platform.python_version()}")
    overhead(a.repeat)
    checks(a.checks)


if __name__ == "__main__":
    main()
