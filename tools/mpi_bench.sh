#!/usr/bin/env bash
# The MPI compositing benchmark (README "MPI"): measured on this machine for
# P = 1..8 ranks (oversubscribed: PoCL held to one thread per rank), then the
# model for P = 64..4096 from the measured per-message, per-byte and
# per-pixel costs and each scheme's exchanged pixels (tools/mpi_bench.cpp).
#   tools/mpi_bench.sh [--quick] [--ranks "1 2 ... 8"] [--size WxH] [--frames N] [--build DIR] [--out DIR]
# Writes OUT/mpi_bench.csv (measured) and OUT/mpi_model.csv (model); chart
# them with tools/plot_mpi.py. --quick: ranks 1-3, 64x64, 2 frames, a small
# model (the ctest).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
out=docs
ranks="1 2 3 4 5 6 7 8"
size=512x512
frames=6
quick=()
model_size=2048x2048
while (($#)); do
  case "$1" in
    --quick) quick=(--quick); ranks="1 2 3"; size=64x64; frames=2; model_size=256x256; shift ;;
    --ranks) ranks=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "mpi_bench.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
bench=$build/tools/mpi_bench
[ -x "$bench" ] || { echo "mpi_bench.sh: $bench is missing (build with CLVR_MPI)" >&2; exit 2; }
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# 96^3 in 32^3 bricks: 27 bricks, enough for 8 ranks.
"$build/tools/make_volume" "$work/vol.raw" 96 96 96 >/dev/null
"$build/src/clvr" convert "$work/vol.raw" "$work/vol.clvr" --dims 96,96,96 --dtype uint8 --brick 32 --quiet
rm -f "$out/mpi_bench.csv"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
costs=""
for p in $ranks; do
  log=$("${MPIEXEC:-mpirun}" --oversubscribe --allow-run-as-root -x POCL_MAX_PTHREAD_COUNT=1 -n "$p" \
        "$bench" measure "$work/vol.clvr" --size "$size" --frames "$frames" --csv "$out/mpi_bench.csv" "${quick[@]}")
  echo "$log"
  [ -n "$costs" ] || costs=$(echo "$log" | sed -n 's/.*costs: alpha \([^ ]*\) s\/message, beta \([^ ]*\) s\/byte.*gamma \([^ ]*\) s\/pixel/\1 \2 \3/p')
done
[ -n "$costs" ] || { echo "mpi_bench.sh: no run with 2 or more ranks measured the costs" >&2; exit 1; }
read -r alpha beta gamma <<<"$costs"
"$bench" model --alpha "$alpha" --beta "$beta" --gamma "$gamma" --size "$model_size" --csv "$out/mpi_model.csv" "${quick[@]}"
echo "wrote $out/mpi_bench.csv and $out/mpi_model.csv"
