#!/usr/bin/env bash
# Renders the README's gallery: the demo volume and a real MRI (Colin27, the
# MNI single-subject T1 template, brain only, from Debian's mricron-data) in
# four modes -- unshaded compositing, shaded (--shading), MIP (--mode mip)
# and an isosurface (--mode iso) -- into docs/gallery/*.png, then prints the
# README's markdown: each picture with the command that made it under it.
#   tools/gallery.sh [--modes unshaded,shaded,mip,iso] [--size WxH] [--build DIR] [--no-install]
# mricron-data is installed with apt-get when its file is missing (unless
# --no-install). Renders use the default OpenCL device; the commands printed
# are those run, with `clvr` for the build's executable.
set -euo pipefail
cd "$(dirname "$0")/.."
modes=unshaded,shaded,mip,iso
size=384x384
build=build
install=1
while (($#)); do
  case "$1" in
    --modes) modes=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --no-install) install=0; shift ;;
    *) echo "usage: $0 [--modes unshaded,shaded,mip,iso] [--size WxH] [--build DIR] [--no-install]" >&2; exit 2 ;;
  esac
done
clvr="$build/src/clvr"
[ -x "$clvr" ] || { echo "gallery: build clvr in $build first" >&2; exit 1; }
colin=/usr/share/mricron/templates/ch2better.nii.gz
if [ ! -f "$colin" ] && ((install)); then
  echo "gallery: installing mricron-data for $colin" >&2
  apt-get install -y -qq mricron-data >&2 || { apt-get update -qq >&2 && apt-get install -y -qq mricron-data >&2; }
fi
[ -f "$colin" ] || { echo "gallery: $colin is missing (apt-get install mricron-data)" >&2; exit 1; }
out=docs/gallery
mkdir -p "$out"

# The view and colour map of each volume and mode, as `clvr render` flags.
# Colin27 is uint8 with a zero background and brain at 50..130: --window auto
# (1st to 99th percentile) spans the brain; inferno keeps grey and white
# matter apart. Its MIP is seen from the front through an opaque grey ramp
# over 70..140 (docs/gallery/colin27-mip-tf.json): the brightest white
# matter along each ray. The demo keeps its own preset.
declare -A input=([demo]="--demo" [colin27]="$colin")
declare -A look=(
  [demo:unshaded]="" [demo:shaded]="--shading" [demo:mip]="--mode mip --tf grayscale"
  [demo:iso]="--mode iso --iso 150"
  [colin27:unshaded]="--tf inferno --window auto" [colin27:shaded]="--tf inferno --window auto --shading"
  [colin27:mip]="--mode mip --tf docs/gallery/colin27-mip-tf.json --orbit 90,0" [colin27:iso]="--mode iso --iso 70 --tf inferno --window auto"
)

IFS=, read -r -a want <<<"$modes"
declare -A cmd
for vol in demo colin27; do
  for mode in "${want[@]}"; do
    [ -n "${look[$vol:$mode]+x}" ] || { echo "gallery: unknown mode '$mode' (expected unshaded, shaded, mip or iso)" >&2; exit 2; }
    png="$out/$vol-$mode.png"
    # shellcheck disable=SC2086  # the flags are words on purpose
    args=(render ${input[$vol]} --size "$size" ${look[$vol:$mode]} -o "$png")
    "$clvr" "${args[@]}" --quiet
    cmd[$vol:$mode]="clvr ${args[*]}"
  done
done

# The markdown: per volume a row of pictures and a row of their commands.
declare -A caption=([demo]="The demo volume (procedural, \`--demo\`):"
                    [colin27]="Colin27 (the MNI T1 template, brain only, 301x370x316 uint8 at 0.5 mm, Debian's \`mricron-data\`):")
declare -A title=([unshaded]="unshaded" [shaded]="shaded (\`--shading\`)" [mip]="MIP (\`--mode mip\`)" [iso]="isosurface (\`--mode iso\`)")
for vol in demo colin27; do
  head="|" rule="|" pics="|" cmds="|"
  for mode in "${want[@]}"; do
    head+=" ${title[$mode]} |"
    rule+=" --- |"
    pics+=" ![$vol, $mode]($out/$vol-$mode.png) |"
    cmds+=" \`${cmd[$vol:$mode]}\` |"
  done
  printf '%s\n\n%s\n%s\n%s\n%s\n\n' "${caption[$vol]}" "$head" "$rule" "$pics" "$cmds"
done
