"""Plots bench/rate_distortion.sh's table: bytes against max absolute error, funcvol and zfp.

usage: plot_rate_distortion.py TABLE.dat OUT.png TITLE FORMAT_VERSION
TABLE.dat rows: e_th funcvol_bytes funcvol_maxe zfp_bytes zfp_maxe
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = [list(map(float, line.split())) for line in open(sys.argv[1]) if line.strip()]
e_th = [r[0] for r in rows]
fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
ax.loglog([r[2] for r in rows], [r[1] for r in rows], "o-", label=f"funcvol (format {sys.argv[4]}, DE)")
ax.loglog([r[4] for r in rows], [r[3] for r in rows], "s--", label="zfp 1.0 (4D, fixed accuracy)")
for e, r in zip(e_th, rows):
    ax.annotate(f"e_th {100 * e:g}%", (r[2], r[1]), textcoords="offset points", xytext=(6, -10),
                fontsize=8)
ax.margins(x=0.12)  # room for the last label
ax.set_xlabel("max |f̂ − f| over every point of every step (data units)")
ax.set_ylabel("compressed bytes (whole series)")
ax.set_title(f"Bytes against max error: {sys.argv[3]}")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2])
