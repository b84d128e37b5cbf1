"""Analyse a shipped model and draw it with its grasp and independent contact regions.

Needs matplotlib, an optional dependency of the package:

    pip install matplotlib        # or: pip install ".[plot]" at the repository root
    python examples/python/plot_regions.py [MODEL.urdf] [OUT.png]

Defaults: models/stapler.urdf, written to stapler-regions.png in the current folder.
"""

import sys
from pathlib import Path

import numpy as np

import chaingrasp

try:
    import matplotlib

    matplotlib.use("Agg")  # files only, no window
    import matplotlib.pyplot as plt
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath
except ImportError:
    sys.exit("this example draws with matplotlib: pip install matplotlib")

REPO = Path(__file__).resolve().parents[2]
model_path = Path(sys.argv[1]) if len(sys.argv) > 1 else REPO / "models" / "stapler.urdf"
out = Path(sys.argv[2]) if len(sys.argv) > 2 else Path(f"{model_path.stem}-regions.png")

model = chaingrasp.load(model_path)
a = chaingrasp.analyze(model, verify=1000)
if not a.force_closure:
    sys.exit(f"{model.name}: no force-closure grasp in {a.iterations} iterations")

fig, ax = plt.subplots(figsize=(8, 5))
for body in model.bodies:
    # One compound path per body: outer loops counter-clockwise, holes clockwise, so the fill
    # leaves the holes open and no edge crosses the body.
    loops = model.outline(body)
    vertices = np.vstack([np.vstack([loop, loop[:1]]) for loop in loops])
    codes = np.concatenate(
        [[MplPath.MOVETO] + [MplPath.LINETO] * (len(loop) - 1) + [MplPath.CLOSEPOLY] for loop in loops]
    )
    ax.add_patch(PathPatch(MplPath(vertices, codes), facecolor="0.92", edgecolor="0.45", lw=0.8))
colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
ax.autoscale_view()
arrow = 0.04 * max(ax.get_xlim()[1] - ax.get_xlim()[0], ax.get_ylim()[1] - ax.get_ylim()[0])
for k, (contact, region) in enumerate(zip(a.contacts, a.regions)):
    color = colors[k % len(colors)]
    ax.scatter(
        region.points[:, 0], region.points[:, 1], s=14, color=color,
        label=f"c{k + 1} on {region.body}: {len(region)} point{'s' if len(region) != 1 else ''}, "
        f"{100 * region.boundary_fraction:.2f}% of its boundary"
        + (" (weakest)" if region.weakest else ""),
    )
    x, y = contact.point
    nx, ny = contact.normal
    ax.annotate(
        "", xy=(x, y), xytext=(x - arrow * nx, y - arrow * ny),
        arrowprops=dict(arrowstyle="->", color=color, lw=1.5),
    )
    ax.plot(x, y, "o", color="black", ms=4)
ax.set_aspect("equal")
ax.set_title(
    f"{model.name}: Q = {a.quality:.4f}, q_min = {a.min_quality:.4f}, "
    f"{a.verification.samples} sampled grasps, {a.verification.violations} violations",
    fontsize=9,
)
ax.legend(loc="best", fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=120)
print(f"{model.name}: Q = {a.quality:.6f}; regions of {[len(r) for r in a.regions]} points; wrote {out}")
