#!/usr/bin/env bash
# The larger-than-RAM benchmark: generates a raw uint8 volume larger than the
# machine's memory (default 3200x3200x3356 = 32 GiB), measures the disk's
# sequential bandwidth, converts the volume with --mem 1G and renders the
# store with --host-mem 2G --device-mem 1G at 512x512, and reports times,
# bytes read and written, MB/s against the disk, and peak RSS of each step.
# Input and store are deleted at the end (and on failure).
#   tools/big_volume_bench.sh [--dims X,Y,Z] [--dir DIR] [--brick N] [--ghost G] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dims=3200,3200,3356
dir=${TMPDIR:-/tmp}/clvr-big-bench
build=build
# 128^3 bricks with one ghost (what trilinear needs): the store is 4.7% larger
# than the input, so input + store fit a 79 GB disk at 32 GiB.
brick=128
ghost=1
while (($#)); do
  case "$1" in
    --dims) dims=$2; shift 2 ;;
    --dir) dir=$2; shift 2 ;;
    --brick) brick=$2; shift 2 ;;
    --ghost) ghost=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "usage: $0 [--dims X,Y,Z] [--dir DIR] [--brick N] [--ghost G] [--build DIR]" >&2; exit 2 ;;
  esac
done
IFS=, read -r nx ny nz <<<"$dims"
bytes=$((nx * ny * nz))
[ -x /usr/bin/time ] || { echo "big_volume_bench: needs /usr/bin/time (apt-get install time)" >&2; exit 1; }
cmake --build "$build" -j2 --target clvr make_volume >/dev/null
clvr="$build/src/clvr"
make_volume="$build/tools/make_volume"

mkdir -p "$dir"
raw="$dir/volume.raw"
store="$dir/volume.clvr"
cleanup() { rm -rf "$raw" "$store" "$dir/ddtest" "$dir"/*.tmp-*; }
trap cleanup EXIT
# Input + store (+ ghosts, + manifest) + the 4 GiB dd test must fit.
ghost_factor=$(awk -v b="$brick" -v g="$ghost" 'BEGIN { printf "%.4f", ((b + 2 * g) / b) ^ 3 }')
need=$(awk -v n="$bytes" -v f="$ghost_factor" 'BEGIN { printf "%.0f", n * (1 + f) + 5 * 2^30 }')
free=$(($(df --output=avail -B1 "$dir" | tail -n 1)))
mem_total=$(awk '/MemTotal/ { print $2 * 1024 }' /proc/meminfo)
gib() { awk -v b="$1" 'BEGIN { printf "%.1f GiB", b / 2^30 }'; }
echo "volume ${nx}x${ny}x${nz} uint8: $(gib "$bytes") (RAM $(gib "$mem_total")); needs $(gib "$need") of disk, $(gib "$free") free"
if ((free < need)); then echo "big_volume_bench: not enough disk space in $dir" >&2; exit 1; fi

# Disk bandwidth: 4 GiB written and read with O_DIRECT (no page cache).
dd_rate() { grep -o '[0-9.]* [GM]B/s' | tail -n 1; }
write_bw=$(dd if=/dev/zero of="$dir/ddtest" bs=64M count=64 oflag=direct conv=fsync 2>&1 | dd_rate)
read_bw=$(dd if="$dir/ddtest" of=/dev/null bs=64M iflag=direct 2>&1 | dd_rate)
rm -f "$dir/ddtest"
echo "disk sequential bandwidth (dd, O_DIRECT, 4 GiB): write $write_bw, read $read_bw"

timed() {  # timed LOG cmd...: runs cmd under /usr/bin/time -v, output in LOG
  local log=$1; shift
  /usr/bin/time -v "$@" >"$log" 2>&1 || { cat "$log" >&2; exit 1; }
}
field() { grep "$1" "$2" | head -n 1 | sed 's/.*: //'; }

timed "$dir/gen.log" "$make_volume" "$raw" "$nx" "$ny" "$nz"
grep make_volume: "$dir/gen.log"

# --levels 0: no pyramid, so input + store still fit the disk.
timed "$dir/convert.log" "$clvr" convert "$raw" "$store" --dims "$dims" --dtype uint8 --mem 1G --brick "$brick" \
      --ghost "$ghost" --levels 0
line=$(grep "clvr: wrote" "$dir/convert.log")
conv_s=$(sed 's/.* in \([0-9.e+-]*\) s.*/\1/' <<<"$line")
conv_read=$(sed 's/.* levels, \([0-9]*\) bytes read.*/\1/' <<<"$line")
conv_written=$(sed 's/.* read, \([0-9]*\) written.*/\1/' <<<"$line")
conv_rss=$(field "Maximum resident set size" "$dir/convert.log")
conv_wall=$(field "Elapsed (wall clock)" "$dir/convert.log")

timed "$dir/render.log" "$clvr" render "$store" -o "$dir/render.png" --size 512x512 --host-mem 2G --device-mem 1G \
      --stats "$dir/render-stats.json"
render_rss=$(field "Maximum resident set size" "$dir/render.log")
render_wall=$(field "Elapsed (wall clock)" "$dir/render.log")
stat() { python3 -c "import json,sys; j=json.load(open('$dir/render-stats.json')); print($1)"; }

awk -v s="$conv_s" -v r="$conv_read" -v w="$conv_written" -v rss="$conv_rss" -v wall="$conv_wall" \
    -v rrss="$render_rss" -v rwall="$render_wall" -v wbw="$write_bw" -v rbw="$read_bw" 'BEGIN {
  printf "convert (--mem 1G):  %.1f s (wall %s), read %.2f GiB, wrote %.2f GiB: %.0f MB/s read + %.0f MB/s written; peak RSS %.0f MiB\n",
         s, wall, r / 2^30, w / 2^30, r / s / 1e6, w / s / 1e6, rss / 1024
  printf "disk (dd O_DIRECT):  read %s, write %s\n", rbw, wbw
  printf "render (512x512, --host-mem 2G --device-mem 1G): wall %s; peak RSS %.0f MiB\n", rwall, rrss / 1024
}'
echo "render stats: total $(stat "round(j['time_s']['total'],1)") s (io $(stat "round(j['time_s']['io'],1)") s, kernel $(stat "round(j['time_s']['kernel'],1)") s), bytes_read $(stat "j['bytes_read']"), blocks $(stat "j['blocks']['rendered']")/$(stat "j['blocks']['total']"), host_mem_peak $(stat "j['host_mem_peak']"), device_mem_peak $(stat "j['device_mem_peak']"), device $(stat "j['device']")"
cp "$dir/render.png" "$build/big_volume_bench.png" 2>/dev/null && echo "image: $build/big_volume_bench.png"
