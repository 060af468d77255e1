#!/usr/bin/env python3
"""Charts tools/mpi_bench.sh's CSVs: left, the compositing time per frame
measured on 1-8 ranks (solid) and what the model predicts for the same
schedules (dashed); right, the model for 64-4096 ranks (solid: rounds and
rank 0's gather; dotted: the rounds alone) with the largest bytes one rank
sends on the second axis.

    /usr/bin/python3 tools/plot_mpi.py docs/mpi_bench.csv docs/mpi_model.csv docs/mpi_bench.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"binary-swap": "tab:blue", "radix-k": "tab:orange", "direct-send": "tab:green"}


def by_scheme(rows):
    out = {}
    for r in rows:
        out.setdefault(r["scheme"], []).append(r)
    return out


def main(measured, model, png):
    meas = by_scheme(csv.DictReader(open(measured)))
    mod = by_scheme(csv.DictReader(open(model)))
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for s, rows in meas.items():
        p = [int(r["ranks"]) for r in rows]
        a.plot(p, [1e3 * float(r["composite_s"]) for r in rows], "o-", color=COLORS[s], label=f"{s} measured")
        a.plot(p, [1e3 * float(r["predicted_s"]) for r in rows], "x--", color=COLORS[s], label=f"{s} model")
    a.set_xlabel("ranks (one 2-core machine, oversubscribed)")
    a.set_ylabel("compositing per frame (ms)")
    a.set_title(f"measured, {next(iter(meas.values()))[0]['size']}", fontsize=10)
    a.grid(True, alpha=0.3)
    a.legend(fontsize=7)
    b2 = b.twinx()
    for s, rows in mod.items():
        p = [int(r["ranks"]) for r in rows]
        b.plot(p, [1e3 * float(r["predicted_s"]) for r in rows], "o-", color=COLORS[s], label=f"{s} with gather")
        b.plot(p, [1e3 * float(r["rounds_s"]) for r in rows], "o:", color=COLORS[s], label=f"{s} rounds")
        b2.plot(p, [float(r["max_rank_bytes_sent"]) / 1e6 for r in rows], "s", color=COLORS[s], alpha=0.35,
                markersize=4)
    b.set_xscale("log", base=2)
    b.set_xlabel("ranks (model)")
    b.set_ylabel("compositing per frame (ms)")
    b2.set_ylabel("largest MB sent by one rank (squares)")
    b.set_title(f"model, {next(iter(mod.values()))[0]['size']}", fontsize=10)
    b.grid(True, alpha=0.3)
    b.legend(fontsize=7, loc="center right")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:4])
