#!/usr/bin/python3
"""Draws the peer benchmark's charts (tools/peer_bench.py): per frame, time
against PSNR (against clvr's converged reference), clvr's curves over its
steps for both classifications and VTK's mappers as points, with the 50 dB
line of the goal.

    tools/plot_peer.py docs/peer_bench.csv docs/    (redraws every frame's chart from the CSV, prints the goal)

Needs python3-matplotlib (Debian package), hence /usr/bin/python3."""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CLVR = [("post", "clvr post-classified", "tab:blue"), ("preintegrated", "clvr pre-integrated", "tab:orange")]
VTK = [("vtk fixed-point", "VTK fixed-point", "tab:green", "s"), ("vtk gpu", "VTK GPU (llvmpipe)", "tab:red", "^")]


def plot_frame(rows, path):
    """One chart of `rows` (one frame's CSV rows, numbers as numbers or strings)."""
    num = lambda r, k: float(r[k])  # noqa: E731
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for method, label, color in CLVR:
        rs = sorted((r for r in rows if r["renderer"] == "clvr" and r["method"] == method),
                    key=lambda r: num(r, "step_voxels"))
        if not rs:
            continue
        ax.plot([num(r, "frame_s") for r in rs], [num(r, "psnr_db") for r in rs], "o-", color=color,
                label=label + " (frame)")
        ax.plot([num(r, "process_s") for r in rs], [num(r, "psnr_db") for r in rs], "o--", color=color,
                alpha=0.35, mfc="none", label=label + " (whole process)")
        for r in rs:
            ax.annotate(f"{num(r, 'step_voxels'):g}", (num(r, "frame_s"), num(r, "psnr_db")), fontsize=7,
                        xytext=(3, 3), textcoords="offset points", color=color)
    for renderer, label, color, marker in VTK:
        rs = sorted((r for r in rows if r["renderer"] == renderer), key=lambda r: num(r, "step_voxels"))
        if not rs:
            continue
        ax.plot([num(r, "frame_s") for r in rs], [num(r, "psnr_db") for r in rs], marker, color=color,
                ms=8, label=label)
        for r in rs:
            ax.annotate(f"{num(r, 'step_voxels'):g}", (num(r, "frame_s"), num(r, "psnr_db")), fontsize=7,
                        xytext=(4, -9), textcoords="offset points", color=color)
    ax.axhline(50.0, color="grey", lw=0.8, ls=":", label="50 dB (the goal)")
    ax.set_xscale("log")
    ax.set_xlabel("time per frame (s, log)")
    ax.set_ylabel("PSNR against the converged reference (dB)")
    ax.set_title(f"{rows[0]['frame']}: clvr and VTK (labels: step in voxels)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def goal_lines(rows):
    """Per frame: clvr's fastest frame at >= 50 dB over VTK fixed-point's at step 0.5 voxel (the goal: <= 0.5),
    from the medians and from the fastest runs (less of a shared machine's load)."""
    num = lambda r, k: float(r[k])  # noqa: E731
    lines = []
    for name in dict.fromkeys(r["frame"] for r in rows):
        rs = [r for r in rows if r["frame"] == name]
        fixed = [r for r in rs if r["renderer"] == "vtk fixed-point" and num(r, "step_voxels") == 0.5]
        good = [r for r in rs if r["renderer"] == "clvr" and num(r, "psnr_db") >= 50.0]
        if not fixed:
            continue
        f = fixed[0]
        if not good:
            lines.append(f"{name}: no clvr frame reaches 50 dB; VTK fixed-point {num(f, 'frame_s'):.4f} s at "
                         f"{num(f, 'psnr_db'):.1f} dB")
            continue
        best = min(good, key=lambda r: num(r, "frame_s"))
        ratio = num(best, "frame_s") / num(f, "frame_s")
        ratio_min = min(num(r, "frame_min_s") for r in good) / num(f, "frame_min_s")
        lines.append(f"{name}: clvr {best['method']} step {num(best, 'step_voxels'):g} {num(best, 'frame_s'):.4f} s "
                     f"at {num(best, 'psnr_db'):.1f} dB vs VTK fixed-point {num(f, 'frame_s'):.4f} s at "
                     f"{num(f, 'psnr_db'):.1f} dB: ratio {ratio:.2f} (fastest runs {ratio_min:.2f}; goal <= 0.5: "
                     f"{'met' if ratio <= 0.5 else 'not met'})")
    return lines


def main():
    if len(sys.argv) != 3:
        raise SystemExit("usage: plot_peer.py CSV OUT_DIR")
    with open(sys.argv[1]) as f:
        rows = list(csv.DictReader(f))
    by_frame = defaultdict(list)
    for r in rows:
        by_frame[r["frame"]].append(r)
    for name, rs in by_frame.items():
        plot_frame(rs, os.path.join(sys.argv[2], f"peer_{name}.png"))
    for line in goal_lines(rows):
        print(line)


if __name__ == "__main__":
    main()
