#!/usr/bin/env python3
"""Plots tools/lod_bench's CSV: PSNR against full resolution versus bytes read
and render time, one point per --lod-pixels setting. Needs python3-matplotlib.
   plot_lod.py lod.csv docs/lod_bytes_time_vs_psnr.png"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
lod = [r for r in rows if r["psnr_db"] != "inf"]
full = [r for r in rows if r["psnr_db"] == "inf"][0]
fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for ax, key, label in ((axes[0], "bytes_read", "bytes read per frame"), (axes[1], "time_s", "render time (s)")):
    xs = [float(r[key]) for r in lod]
    ys = [float(r["psnr_db"]) for r in lod]
    ax.plot(xs, ys, "o-", label="--lod auto")
    for r, x, y in zip(lod, xs, ys):
        ax.annotate(r["lod_pixels"] + " px", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.axvline(float(full[key]), color="grey", ls="--", label="--lod 0 (full resolution)")
    ax.set_xscale("log")
    ax.set_xlabel(label)
    ax.set_ylabel("PSNR against --lod 0 (dB)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.suptitle(f"clvr level of detail: {full['size']}^3 uint8 into {full['image']}x{full['image']}, "
             "2-core Xeon, PoCL CPU device")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
