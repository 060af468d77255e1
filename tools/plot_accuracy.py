#!/usr/bin/python3
"""Draws the charts of tools/accuracy_sweep's CSV: render time against PSNR
(one Pareto curve per classification method, per scene) and PSNR against step,
and prints per method the figures at the default settings and the step each
needs for a target PSNR.

    tools/plot_accuracy.py sweep.csv docs/ [--target-db 40] [--machine TEXT]

Needs python3-matplotlib (Debian package), hence /usr/bin/python3."""
import argparse
import csv
import math
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METHODS = [("post", "post-classified", "tab:blue"), ("preintegrated", "pre-integrated", "tab:orange")]


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("step_voxels", "ert", "time_median_s", "psnr_db", "max_abs", "rmse", "frac_over_1_255",
                  "converged_step"):
            r[k] = float(r[k])
        r["blocks"] = int(r["blocks"])
    return rows


def step_rows(rows, scene, method):
    """The step sweep: ert 1, the many-blocks budget, sorted by step."""
    sel = [r for r in rows if r["scene"] == scene and r["classify"] == method and r["ert"] == 1.0
           and r["budget"] == "many"]
    return sorted(sel, key=lambda r: r["step_voxels"])


def pareto(points):
    """The points no other point beats in both time and PSNR, by time."""
    best, out = -math.inf, []
    for t, p in sorted(points):
        if p > best:
            out.append((t, p))
            best = p
    return out


def step_for(rows, target):
    """The largest step (voxels) reaching `target` dB, interpolated in log step;
    minus the coarsest step when that already reaches it, None if none does."""
    rows = sorted(rows, key=lambda r: -r["step_voxels"])  # coarse to fine
    if rows and rows[0]["psnr_db"] >= target:
        return -rows[0]["step_voxels"]  # negative: already reached at the coarsest step swept
    for a, b in zip(rows, rows[1:]):
        if b["psnr_db"] >= target:
            la, lb = math.log(a["step_voxels"]), math.log(b["step_voxels"])
            w = (target - a["psnr_db"]) / (b["psnr_db"] - a["psnr_db"])
            return math.exp(la + w * (lb - la))
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("outdir")
    ap.add_argument("--target-db", type=float, default=40.0)
    ap.add_argument("--machine", default="")
    a = ap.parse_args()
    rows = load(a.csv)
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    os.makedirs(a.outdir, exist_ok=True)
    title = "clvr speed against accuracy" + (f" ({a.machine})" if a.machine else "")

    # Time against PSNR: each method's step sweep and its Pareto front; the
    # early-termination and budget variants as markers.
    fig, axes = plt.subplots(1, len(scenes), figsize=(5 * len(scenes), 4.2), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        for method, label, colour in METHODS:
            pts = [(r["time_median_s"] * 1e3, r["psnr_db"]) for r in step_rows(rows, scene, method)]
            front = pareto(pts)
            ax.plot([p[0] for p in front], [p[1] for p in front], "-o", color=colour, label=f"{label} (step sweep)",
                    ms=4)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", color=colour, ms=3, alpha=0.35)
            ert = [r for r in rows if r["scene"] == scene and r["classify"] == method and r["ert"] < 1.0]
            ax.plot([r["time_median_s"] * 1e3 for r in ert], [r["psnr_db"] for r in ert], "v", color=colour,
                    ms=6, mfc="none", label=f"{label}, ert 0.99/0.95/0.9 at step 0.5")
            bud = [r for r in rows if r["scene"] == scene and r["classify"] == method and r["budget"] != "many"]
            ax.plot([r["time_median_s"] * 1e3 for r in bud], [r["psnr_db"] for r in bud], "s", color=colour,
                    ms=6, mfc="none", label=f"{label}, 1 and 8 blocks at step 0.5")
        ax.axhline(a.target_db, color="grey", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_xlabel("median render time (ms)")
        ax.set_ylabel("PSNR against the converged reference (dB)")
        ax.set_title(scene)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7, loc="lower right")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(a.outdir, "accuracy_time_vs_psnr.png"), dpi=110)

    # PSNR against step.
    fig, axes = plt.subplots(1, len(scenes), figsize=(5 * len(scenes), 4.2), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        for method, label, colour in METHODS:
            sr = step_rows(rows, scene, method)
            ax.plot([r["step_voxels"] for r in sr], [r["psnr_db"] for r in sr], "-o", color=colour, label=label, ms=4)
        ax.axhline(a.target_db, color="grey", lw=0.8, ls="--")
        ax.axvline(0.5, color="grey", lw=0.8, ls=":")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("step (voxels; default 0.5 dotted)")
        ax.set_ylabel("PSNR (dB)")
        ax.set_title(scene)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(a.outdir, "accuracy_step_vs_psnr.png"), dpi=110)

    # The figures for the README and the closing note.
    # Defaults: step 0.5 voxel, ert 1, and the default budget (half the
    # device's memory), which holds these volumes in one block.
    print(f"| scene | method | time at defaults, median (min) ms | PSNR (dB) | RMSE | max abs | >1/255 |"
          f" step for {a.target_db:g} dB |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    need = defaultdict(dict)
    for scene in scenes:
        for method, label, _ in METHODS:
            sr = step_rows(rows, scene, method)
            d = [r for r in rows if r["scene"] == scene and r["classify"] == method and r["ert"] == 1.0
                 and r["budget"] == "one" and abs(r["step_voxels"] - 0.5) < 1e-9][0]
            s = step_for(sr, a.target_db)
            need[scene][method] = s
            print(f"| {scene} | {label} | {d['time_median_s'] * 1e3:.1f} ({float(d['time_min_s']) * 1e3:.1f}) |"
                  f" {d['psnr_db']:.1f} | {d['rmse']:.2g} | {d['max_abs']:.3g} | {100 * d['frac_over_1_255']:.1f}% |"
                  f" {'not reached' if s is None else (f'>= {-s:.3g} voxel (coarsest swept)' if s < 0 else f'{s:.3g} voxel')} |")
    hardest = min(scenes, key=lambda sc: abs(need[sc]["post"] or 0.0))
    print(f"\nhardest scene (smallest post-classified step for {a.target_db:g} dB): {hardest}")
    for scene in scenes:
        conv = [r for r in rows if r["scene"] == scene][0]
        print(f"converged reference step for {scene}: {conv['converged_step']:.5g} world units "
              f"(last halving changed {float(conv['converged_change']):.2g})")


if __name__ == "__main__":
    main()
