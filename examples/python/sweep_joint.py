"""Open the scissors step by step and print, at each angle, the quality of the grasp found and the
size of each contact's region (boundary points and arc length).

    python examples/python/sweep_joint.py
"""

from pathlib import Path

import numpy as np

import chaingrasp

MODEL = Path(__file__).resolve().parents[2] / "models" / "scissors.urdf"

closed = chaingrasp.load(MODEL)
print(f"{'pivot':>6} {'Q':>9}  region points per contact   arc length")
for angle in np.linspace(-0.3, 0.5, 9):
    model = closed.with_joints(pivot=float(angle))  # the file is read once
    a = chaingrasp.analyze(model, mu=0.5, seed=1)
    if not a.force_closure:
        print(f"{angle:6.2f} {'-':>9}  no force-closure grasp in {a.iterations} iterations")
        continue
    sizes = " ".join(f"{len(r):3d}" for r in a.regions)
    arc = sum(r.arc_length for r in a.regions)
    print(f"{angle:6.2f} {a.quality:9.5f}  {sizes:<26} {arc:.4f}")
