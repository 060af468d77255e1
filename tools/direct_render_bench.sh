#!/usr/bin/env bash
# Direct render against convert + store render, for the same file, side by
# side in one run: a procedural uint8 volume (tools/make_volume) written as
# raw, NIfTI (.nii), gzip NRRD, .nii.gz and zlib MetaImage; for each, the
# median wall time of `clvr render FILE` against that of `clvr convert FILE`
# plus `clvr render STORE`, and their ratio (the goal: <= 1.2). Compressed
# files are also timed through the store cache (--host-mem below twice the
# volume): the first render converts into the cache, the second reuses it.
# Renders use --tf grey at --size; the kernel cache is warmed first, and the
# store cache lives in a temporary CLVR_CACHE_DIR.
#   tools/direct_render_bench.sh [--quick] [--dims X,Y,Z] [--size WxH] [--reps N] [--build DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
dims=384,384,256
size=384x384
reps=3
build=build
while (($#)); do
  case "$1" in
    --quick) dims=128,64,64; size=48x48; reps=1; shift ;;
    --dims) dims=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "usage: $0 [--quick] [--dims X,Y,Z] [--size WxH] [--reps N] [--build DIR]" >&2; exit 2 ;;
  esac
done
IFS=, read -r nx ny nz <<<"$dims"
bytes=$((nx * ny * nz))
clvr="$build/src/clvr"
make_volume="$build/tools/make_volume"
[ -x "$clvr" ] && [ -x "$make_volume" ] || { echo "direct_render_bench: build clvr and make_volume in $build first" >&2; exit 1; }
dir=$(mktemp -d "${TMPDIR:-/tmp}/clvr-direct-bench.XXXXXX")
trap 'rm -rf "$dir"' EXIT
export CLVR_CACHE_DIR="$dir/cache"
unset CLVR_STORE_CACHE

"$make_volume" "$dir/v.raw" "$nx" "$ny" "$nz" >/dev/null
/usr/bin/python3 - "$dir" "$nx" "$ny" "$nz" <<'PY'
import gzip, struct, sys, zlib
d, nx, ny, nz = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
raw = open(d + "/v.raw", "rb").read()
hdr = bytearray(348)
struct.pack_into("<i", hdr, 0, 348)
struct.pack_into("<8h", hdr, 40, 3, nx, ny, nz, 1, 1, 1, 1)
struct.pack_into("<hh", hdr, 70, 2, 8)  # uint8, 8 bits
struct.pack_into("<8f", hdr, 76, 1, 1, 1, 1, 1, 1, 1, 1)
struct.pack_into("<f", hdr, 108, 352.0)
hdr[344:348] = b"n+1\0"
nii = bytes(hdr) + b"\0" * 4 + raw
open(d + "/v.nii", "wb").write(nii)
open(d + "/v.nii.gz", "wb").write(gzip.compress(nii, 6))
nrrd = b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: %d %d %d\nencoding: gzip\n\n" % (nx, ny, nz)
open(d + "/v.nrrd", "wb").write(nrrd + gzip.compress(raw, 6))
mha = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = True\n"
       "DimSize = %d %d %d\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" % (nx, ny, nz)).encode()
open(d + "/v.mha", "wb").write(mha + zlib.compress(raw, 6))
PY
raw_flags=(--dims "$dims" --dtype uint8)
view=(--tf grey --size "$size")
"$clvr" render --demo -o "$dir/warm.png" --size 32x32 2>/dev/null  # kernels built once, outside the timings

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
median() { tr ' ' '\n' | awk 'NF' | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
# run_timed VAR cmd...: the command's wall seconds in VAR (its output in $dir/last.log).
run_timed() {
  local var=$1; shift
  local t0; t0=$(now)
  "$@" >"$dir/last.log" 2>&1 || { cat "$dir/last.log" >&2; exit 1; }
  printf -v "$var" '%s' "$(elapsed "$t0" "$(now)")"
}
mode_of() { /usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(j["input"]["mode"], j["input"]["bytes_decoded"])' "$1"; }

# row FILE STATS DIRECT CONVERT STORE [NOTE]: one line of the table.
row() {
  local mode decoded
  read -r mode decoded <<<"$(mode_of "$2")"
  printf '%-8s %-13s %9s %9s %9s %6s  %s%s\n' "$1" "$mode" "$3" "$4" "$5" \
    "$(awk -v d="$3" -v c="$4" -v s="$5" 'BEGIN { printf "%.2f", d / (c + s) }')" "$decoded" "${6:-}"
}

echo "volume ${nx}x${ny}x${nz} uint8 ($bytes bytes), image $size, median of $reps; $(nproc) cores"
printf '%-8s %-13s %9s %9s %9s %6s  %s\n' file mode direct_s convert_s store_s ratio "bytes decoded"
for f in v.raw v.nii v.nrrd v.nii.gz v.mha; do
  flags=()
  [ "$f" = v.raw ] && flags=("${raw_flags[@]}")
  d_all="" c_all="" s_all=""
  for ((r = 0; r < reps; ++r)); do
    rm -rf "$dir/s.clvr"
    run_timed td "$clvr" render "$dir/$f" -o "$dir/d.png" "${view[@]}" "${flags[@]}" --stats "$dir/d.json"
    run_timed tc "$clvr" convert "$dir/$f" "$dir/s.clvr" "${flags[@]}"
    run_timed ts "$clvr" render "$dir/s.clvr" -o "$dir/s.png" "${view[@]}"
    d_all+="$td " c_all+="$tc " s_all+="$ts "
  done
  td=$(median <<<"$d_all") tc=$(median <<<"$c_all") ts=$(median <<<"$s_all")
  row "$f" "$dir/d.json" "$td" "$tc" "$ts"
  # Too big for memory (half of --host-mem, 2 * bytes - 1, is below the
  # volume): uncompressed files are read in place; compressed ones go through
  # the store cache, where the first render converts and the second reuses.
  # (The budget must still hold a brick and a block's staging buffer.)
  small=$((2 * bytes - 1))
  f_all="" u_all=""
  for ((r = 0; r < reps; ++r)); do
    rm -rf "$CLVR_CACHE_DIR/stores"
    run_timed tf "$clvr" render "$dir/$f" -o "$dir/c.png" "${view[@]}" "${flags[@]}" --host-mem "$small" \
      --stats "$dir/c.json"
    run_timed tu "$clvr" render "$dir/$f" -o "$dir/u.png" "${view[@]}" "${flags[@]}" --host-mem "$small" \
      --stats "$dir/u.json"
    f_all+="$tf " u_all+="$tu "
  done
  case "$f" in v.raw | v.nii) row "$f" "$dir/u.json" "$(median <<<"$u_all")" "$tc" "$ts" " (too big for memory)"; continue ;; esac
  row "$f" "$dir/c.json" "$(median <<<"$f_all")" "$tc" "$ts" " (first render)"
  row "$f" "$dir/u.json" "$(median <<<"$u_all")" "$tc" "$ts" " (cache reused)"
done
