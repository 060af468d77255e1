#!/usr/bin/env python3
"""Charts tools/partition_compare's CSV, per scene, each partition's time
against the bytes it read: out of core (--ooc) the cold first frame and the
8-frame turntable, in core the frame's median time.

    /usr/bin/python3 tools/plot_partition.py docs/partition_ooc.csv docs/partition_ooc.png
    /usr/bin/python3 tools/plot_partition.py docs/partition_ooc_iso.csv docs/partition_ooc_iso.png
    /usr/bin/python3 tools/plot_partition.py docs/partition_incore.csv docs/partition_incore.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(src, out):
    rows = list(csv.DictReader(open(src)))
    scenes = sorted({r["scene"] for r in rows}, key=[r["scene"] for r in rows].index)
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 3.8), squeeze=False)
    markers = {"semi": "*", "octree": "s"}
    ooc = "first_s" in rows[0]
    series = [("first_s", "tab:blue", "cold first frame"), ("turntable_s", "tab:orange", "whole turntable")] \
        if ooc else [("time_s", "tab:green", "in-core frame (paired median)")]
    for ax, scene in zip(axes[0], scenes):
        for r in (r for r in rows if r["scene"] == scene):
            mb = int(r["bytes_read"]) / 1e6
            m = markers.get(r["partition"], "o")
            size = 160 if r["partition"] == "semi" else 60
            for key, colour, _ in series:
                ax.scatter(mb, float(r[key]), marker=m, s=size, color=colour)
            ax.annotate(r["partition"].replace("uniform:", "u"), (mb, float(r[series[-1][0]])), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
        ax.set_title(scene, fontsize=10)
        ax.set_xlabel("bytes read over the turntable (MB)" if ooc else "bytes read (MB)")
        ax.set_ylabel("seconds")
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    for _, colour, label in series:
        axes[0][0].scatter([], [], color=colour, label=label)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
