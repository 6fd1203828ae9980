#!/usr/bin/python3
"""funcvol from Python in a few lines: encode a numpy field, look at what it stored, evaluate a
slice, and draw it beside the original.

    PYTHONPATH=build/python /usr/bin/python3 examples/python_quickstart.py [OUT_DIR]

Writes OUT_DIR/quickstart.fvol and OUT_DIR/quickstart_slice.png (default OUT_DIR: out/quickstart).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import funcvol

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "quickstart")
os.makedirs(out, exist_ok=True)

# A field on scattered points: two blobs, one of them moving, 20,000 points, 10 steps.
rng = np.random.default_rng(7)
points = rng.uniform(0.0, 1.0, size=(20000, 3))
def field(t):
    a = np.exp(-np.sum((points - [0.3 + 0.03 * t, 0.5, 0.5]) ** 2, axis=1) / (2 * 0.1 ** 2))
    b = 0.6 * np.exp(-np.sum((points - [0.7, 0.4, 0.6]) ** 2, axis=1) / (2 * 0.15 ** 2))
    return (10.0 + 5.0 * a + 5.0 * b).astype(np.float32)
values = np.stack([field(t) for t in range(10)])

# Encode: every point of every step within 5 % of the step's value range.
seq = funcvol.encode(points, values, os.path.join(out, "quickstart.fvol"), error=0.05,
                     overwrite=True)
size = os.path.getsize(os.path.join(out, "quickstart.fvol"))
print(f"{len(seq)} steps, {seq.info['functions']} functions, {size:,} bytes "
      f"(the input: {values.nbytes:,} bytes of float32 values)")
for frame in seq.frames[:4]:
    print(f"  step {frame['step']}: {frame['kind']:<11} e_max {frame['e_max']:.4f}")
worst = max(e for e, _ in funcvol.verify(seq, points, values))
print(f"worst e_max over all steps, measured here: {worst:.4f} (e_th 0.05)")

# A slice z = 0.5 at step 4 and halfway to step 5, on a 200 × 200 grid.
n = 200
x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
plane = np.stack([x.ravel(), y.ravel(), np.full(n * n, 0.5)], axis=1)
at4 = seq.eval(plane, step=4).reshape(n, n)
at45 = seq.eval(plane, time=4.5).reshape(n, n)

fig, axes = plt.subplots(1, 2, figsize=(10, 4.4), constrained_layout=True)
for ax, image, title in zip(axes, (at4, at45), ("step 4", "time 4.5 (between steps)")):
    shown = ax.imshow(image, origin="lower", extent=(0, 1, 0, 1), cmap="viridis",
                      vmin=values.min(), vmax=values.max())
    ax.set_title(f"decoded field at z = 0.5, {title}")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
fig.colorbar(shown, ax=axes, label="value (data units)")
fig.suptitle(f"funcvol quickstart: {seq.info['functions']} Gaussians stored for 10 steps of 20,000 "
             f"points, e_max ≤ {worst:.3f} of the range")
fig.savefig(os.path.join(out, "quickstart_slice.png"), dpi=110)
print(f"wrote {os.path.join(out, 'quickstart_slice.png')}")
