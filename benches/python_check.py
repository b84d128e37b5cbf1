"""Times `check` on a prepared model against scipy's ConvexHull on the same wrenches, and
`check_many` against a loop of `check` (a benchmark, not a test; needs scipy).

    python benches/python_check.py [MODEL.urdf ...]

For each model: 1,000 random grasps (on the bodies of the analysis's contacts, as
`benches/python_overhead.py` draws them; fixed seed), decided three ways in the
same process: a loop of `chaingrasp.check`, a loop of `scipy.spatial.ConvexHull` on each grasp's
primitive wrenches (`Check.wrenches`, taken beforehand) with its quality read off the facet
offsets, and then 10,000 grasps by `check_many` (all cores, then one thread: `jobs=1`) against a
loop of `check`. Prints the best of three repeats of each: a shared machine's noise only ever
adds time, and the loop of 10,000 once varied by a third from one run to the next.
"""

import sys
import time
from pathlib import Path

import numpy as np

import chaingrasp

try:
    from scipy.spatial import ConvexHull, QhullError
except ImportError:
    sys.exit("this benchmark compares with scipy: pip install scipy")

REPO = Path(__file__).resolve().parents[1]
DEFAULT = ["paper-2link.urdf", "paper-3link.urdf", "paper-4link-a.urdf", "paper-4link-b.urdf",
           "stapler.urdf"]


def best(f, repeats=3):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def random_grasps(model, bodies, n, rng):
    """n grasps with a contact on each of `bodies` (a body named twice gets two), each at a point
    drawn at random, never one point twice (a grasp takes each point once)."""
    sizes = {b: len(model.boundary(b)[0]) for b in model.bodies}
    counts = {b: bodies.count(b) for b in bodies}
    grasps = []
    for _ in range(n):
        picks = {b: iter(rng.choice(sizes[b], size=k, replace=False)) for b, k in counts.items()}
        grasps.append([f"{b}:{next(picks[b])}" for b in bodies])
    return grasps


def scipy_quality(w):
    try:
        h = ConvexHull(w)
    except QhullError:
        return None
    return -h.equations[:, -1].max()


def main(paths):
    rng = np.random.default_rng(7)
    print(f"{'model':<16} {'dim':>3} {'check x1000':>12} {'scipy x1000':>12} {'ratio':>6}"
          f" {'check x1e4':>11} {'check_many x1e4':>16} {'ratio':>6} {'jobs=1':>9} {'ratio':>6}")
    for path in paths:
        model = chaingrasp.load(path)
        bodies = [c.body for c in chaingrasp.analyze(model).contacts]
        grasps = random_grasps(model, bodies, 1000, rng)
        wrenches = [chaingrasp.check(model, g).wrenches for g in grasps]
        t_check = best(lambda: [chaingrasp.check(model, g) for g in grasps])
        t_scipy = best(lambda: [scipy_quality(w) for w in wrenches])
        many = random_grasps(model, bodies, 10_000, rng)
        t_loop = best(lambda: [chaingrasp.check(model, g) for g in many])
        t_many = best(lambda: chaingrasp.check_many(model, many))
        t_one = best(lambda: chaingrasp.check_many(model, many, jobs=1))
        fc = chaingrasp.check_many(model, many)["force_closure"].mean()
        print(f"{model.name:<16} {model.dimension:>3} {t_check * 1e3:>10.1f}ms {t_scipy * 1e3:>10.1f}ms"
              f" {t_scipy / t_check:>5.2f}x {t_loop * 1e3:>9.0f}ms {t_many * 1e3:>14.1f}ms"
              f" {t_loop / t_many:>5.1f}x {t_one * 1e3:>7.1f}ms {t_loop / t_one:>5.1f}x"
              f"  ({fc:.0%} force-closure)")


if __name__ == "__main__":
    main([Path(p) for p in sys.argv[1:]] or [REPO / "models" / m for m in DEFAULT])
