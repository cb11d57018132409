#!/usr/bin/env python3
"""Figure like the study's Fig. 8: breakout cross-sections (the breakout_section.png of several
cases) side by side, two to a row, each under its label.
Usage: plot_montage.py figure.png title label=image.png [label=image.png ...]"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

out, title = sys.argv[1], sys.argv[2]
panels = [a.split("=", 1) for a in sys.argv[3:]]
cols = min(2, len(panels))
rows = math.ceil(len(panels) / cols)
fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 7.3 * rows), squeeze=False)
for ax in axes.flat:
    ax.axis("off")
for ax, (label, png) in zip(axes.flat, panels):
    ax.imshow(mpimg.imread(png))
    ax.set_title(label, fontsize=15)
fig.suptitle(title, fontsize=17)
fig.tight_layout(rect=(0, 0, 1, 0.97))  # leave the suptitle its own band
fig.savefig(out, dpi=90)
