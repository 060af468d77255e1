#!/usr/bin/env bash
# The out-of-core benchmark of a frame sequence: a store several times larger
# than --host-mem (that the device budget holds), rendered cold, against the
# disk's bandwidth and the compute-only frame measured in the same run.
#   1. disk: the page cache dropped, dd reads the store's bricks.bin;
#   2. cold: the page cache dropped, an 8-frame turntable in one process;
#   3. compute-only: the same turntable twice in one process with a warm page
#      cache; its second lap has every block resident, so each frame's time
#      is pure compute (cast + composite) for its camera.
# It prints the three goal ratios of the performance issue:
#   first frame / max(bytes read / disk bandwidth, compute-only frame)  (goal <= 1.2)
#   later turntable frames / compute-only frame of the same camera      (goal <= 1.1, max over frames)
#   bytes read / bytes of the blocks that contribute                    (goal <= 1.1)
# and that frames 2..N read and upload nothing.
#   tools/ooc_bench.sh [--quick] [--dims X,Y,Z] [--size WxH] [--frames N] [--host-mem B] [--device-mem B]
#                      [--tf FILE] [--dir DIR] [--build DIR] [--no-build] [--keep]
# --quick: a 128^3 volume, 64x64, 3 frames, no cache dropping (CI runs it; its
# "cold" figures are then warm). Dropping the page cache needs root.
set -euo pipefail
cd "$(dirname "$0")/.."
dims=768,768,768
size=256x256
frames=8
host_mem=128M
device_mem=1G
dir=${TMPDIR:-/tmp}/clvr-ooc-bench
build=build
tf=
quick=0
do_build=1
keep=0
while (($#)); do
  case "$1" in
    --quick) quick=1; dims=128,128,128; size=64x64; frames=3; host_mem=4M; device_mem=256M; shift ;;
    --dims) dims=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --host-mem) host_mem=$2; shift 2 ;;
    --device-mem) device_mem=$2; shift 2 ;;
    --tf) tf=$2; shift 2 ;;
    --dir) dir=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --keep) keep=1; shift ;;
    *) echo "usage: $0 [--quick] [--dims X,Y,Z] [--size WxH] [--frames N] [--host-mem B] [--device-mem B] [--tf FILE] [--dir DIR] [--build DIR] [--no-build] [--keep]" >&2; exit 2 ;;
  esac
done
((do_build)) && cmake --build "$build" -j2 --target clvr make_volume >/dev/null
clvr="$build/src/clvr"
make_volume="$build/tools/make_volume"
IFS=, read -r nx ny nz <<<"$dims"

mkdir -p "$dir"
store="$dir/volume-${nx}x${ny}x${nz}.clvr"
cleanup() { rm -rf "$dir/volume.raw" "$dir"/frames "$dir"/*.json.tmp*; ((keep)) || rm -rf "$store"; }
trap cleanup EXIT
drop() {  # empties the page cache (not in quick mode)
  if ((quick)); then return; fi
  sync
  echo 3 >/proc/sys/vm/drop_caches 2>/dev/null || { echo "ooc_bench: dropping the page cache needs root" >&2; exit 1; }
}

if [ ! -d "$store" ]; then
  "$make_volume" "$dir/volume.raw" "$nx" "$ny" "$nz" >/dev/null
  "$clvr" convert "$dir/volume.raw" "$store" --dims "$dims" --dtype uint8 --levels 0 2>/dev/null
  rm -f "$dir/volume.raw"
fi
# A semi-transparent transfer function over the ball and plates make_volume writes.
if [ -z "$tf" ]; then
  tf="$dir/tf.json"
  echo '{"points": [[0,0,0,0,0],[40,0,0,0,0],[120,0.9,0.5,0.2,0.004],[255,1,1,0.9,0.02]], "unit_distance": 1}' >"$tf"
fi
store_bytes=$(stat -c %s "$store/bricks.bin")

# 1. Disk bandwidth, cold.
drop
t0=$(date +%s.%N)
dd if="$store/bricks.bin" of=/dev/null bs=16M 2>/dev/null
t1=$(date +%s.%N)
disk_bw=$(awk -v b="$store_bytes" -v a="$t0" -v c="$t1" 'BEGIN { printf "%.0f", b / (c - a) }')

common=(--size "$size" --tf "$tf" --host-mem "$host_mem" --device-mem "$device_mem")
mkdir -p "$dir/frames"
# 2. The turntable, cold.
drop
"$clvr" render "$store" -o "$dir/frames/cold.png" --frames "$frames" "${common[@]}" --stats "$dir/cold.json" 2>/dev/null
# 3. Compute-only: the same cameras twice (a camera path of the turntable's orbits), warm.
python3 - "$frames" "$dir/path.json" <<'EOF'
import json, sys
n = int(sys.argv[1])
keys = [{"orbit": [30 + k * 360.0 / n, 20, 3]} for k in range(n)] * 2
json.dump({"keyframes": keys}, open(sys.argv[2], "w"))
EOF
"$clvr" render "$store" -o "$dir/frames/warm.png" --camera-path "$dir/path.json" "${common[@]}" \
  --stats "$dir/warm.json" 2>/dev/null

python3 - "$dir/cold.json" "$dir/warm.json" "$disk_bw" "$store_bytes" "$host_mem" "$device_mem" "$size" "$quick" <<'EOF'
import json, sys
cold, warm = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
bw, store, quick = float(sys.argv[3]), int(sys.argv[4]), sys.argv[8] == "1"
cf, wf = cold["frames"], warm["frames"]
n = len(cf)
compute = [f["time_s"]["total"] for f in wf[n:]]  # second lap: every block resident
f0 = cf[0]
io_s = f0["bytes_read"] / bw
goal1 = f0["time_s"]["total"] / max(io_s, compute[0])
later = [cf[k]["time_s"]["total"] / compute[k] for k in range(1, n)]
goal2 = max(later) if later else 0.0
goal3 = f0["bytes_read"] / max(1, f0["bytes_contributing"])
quiet = all(cf[k]["bytes_read"] == 0 and cf[k]["bytes_uploaded"] == 0 for k in range(1, n))
print(f"store {store / 2**20:.0f} MiB, --host-mem {sys.argv[5]}, --device-mem {sys.argv[6]}, {sys.argv[7]}, "
      f"{n} frames, device {f0['device']}{' (quick: caches not dropped)' if quick else ''}")
print(f"disk (dd, cold): {bw / 1e6:.0f} MB/s")
print(f"first frame, cold: {f0['time_s']['total']:.2f} s (io {f0['time_s']['io']:.2f} s, kernel "
      f"{f0['time_s']['kernel']:.2f} s), read {f0['bytes_read'] / 2**20:.1f} MiB = {io_s:.2f} s of disk, "
      f"{f0['blocks']['rendered']} blocks; host_mem_peak {f0['host_mem_peak'] / 2**20:.1f} MiB")
print(f"compute-only frame (same camera, every block resident): {compute[0]:.2f} s")
print("later frames: " + ", ".join(f"{cf[k]['time_s']['total']:.2f}/{compute[k]:.2f}" for k in range(1, n)) +
      " s (turntable/compute-only)")
print(f"goal 1: first frame / max(io, compute) = {goal1:.2f} (goal <= 1.2)")
print(f"goal 2: later frame / compute-only, max = {goal2:.2f} (goal <= 1.1); frames 2..N read and upload nothing: "
      f"{'yes' if quiet else 'NO'}")
print(f"goal 3: bytes read / contributing = {goal3:.3f} (goal <= 1.1)")
if not quiet:
    sys.exit(1)
EOF
