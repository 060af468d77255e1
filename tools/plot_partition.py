#!/usr/bin/env python3
"""Charts tools/partition_compare --ooc's CSV: per scene, each partition's
cold first-frame time and 8-frame turntable time against the bytes it read.

    /usr/bin/python3 tools/plot_partition.py docs/partition_ooc.csv docs/partition_ooc.png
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
    for ax, scene in zip(axes[0], scenes):
        for r in (r for r in rows if r["scene"] == scene):
            mb = int(r["bytes_read"]) / 1e6
            m = markers.get(r["partition"], "o")
            size = 160 if r["partition"] == "semi" else 60
            ax.scatter(mb, float(r["first_s"]), marker=m, s=size, color="tab:blue")
            ax.scatter(mb, float(r["turntable_s"]), marker=m, s=size, color="tab:orange")
            ax.annotate(r["partition"].replace("uniform:", "u"), (mb, float(r["turntable_s"])), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
        ax.set_title(scene, fontsize=10)
        ax.set_xlabel("bytes read over the turntable (MB)")
        ax.set_ylabel("seconds")
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    axes[0][0].scatter([], [], color="tab:blue", label="cold first frame")
    axes[0][0].scatter([], [], color="tab:orange", label="whole turntable")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
