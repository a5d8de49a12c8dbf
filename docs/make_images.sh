#!/bin/sh
# Makes the pictures in docs/images/ from the bundled data with the built tools: the demo's pipeline stage by
# stage (DEM terrain, building solids, U*'s joined shell, the simplified shell) and the radio materials of a
# Sionna RT scene (the bundled Munich buildings). Usage: docs/make_images.sh [BIN_DIR] (default build/bin).
set -eu
bin=${1:-build/bin}
here=$(cd "$(dirname "$0")" && pwd)
data="$here/../examples/data"
out="$here/images"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
dem="$data/capetown/3318CD_clip_utm34s.tif"
fp="$data/capetown/fp_proj_z-ue.geojson"
size=800x520
"$bin/tbld-terrain" -q --grid "$dem" -o "$tmp/terrain.ply"
"$bin/tbld-preview" -q "$tmp/terrain.ply" -o "$out/1-terrain.png" --size $size --frame all
"$bin/tbld-buildings" -q --footprints "$fp" --footprints-crs EPSG:32734 --terrain "$dem" -o "$tmp/solids.ply"
"$bin/tbld-preview" -q "$tmp/solids.ply" -o "$out/2-solids.png" --size $size --by label
"$bin/tbld-scene" --demo -q --no-simplify -o "$tmp/ustar.ply"
"$bin/tbld-preview" -q "$tmp/ustar.ply" -o "$out/3-ustar.png" --size $size --by label
"$bin/tbld-scene" --demo -q -o "$tmp/scene.ply"
"$bin/tbld-preview" -q "$tmp/scene.ply" -o "$out/4-simplified.png" --size $size
"$bin/tbld-solids" -q "$data/munich" --parts-sep -itu_ --bottom -1 -o "$tmp/munich.ply"
"$bin/tbld-preview" -q "$tmp/munich.ply" -o "$out/5-munich-materials.png" --size $size --azimuth 150 --elevation 30
echo "docs/make_images.sh: $(ls "$out" | wc -l) pictures in $out"
