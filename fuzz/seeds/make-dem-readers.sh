#!/usr/bin/env bash
# Seeds of the dem_readers fuzz target, cut from the sample DEM
# (docs/sample-dem/hillside.tif) by GDAL's command-line tools: small
# GeoTIFFs in each layout the reader supports, and ESRI ASCII grids with
# and without their .prj. The first byte of a seed picks the reader
# (0 GeoTIFF, 1 grid, 2 .prj NUL grid). Run from the repository root.
set -euo pipefail
out=fuzz/seeds/dem_readers
src=docs/sample-dem/hillside.tif
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cut=(-q -srcwin 60 130 12 10)
tif() { # name, creation options...
  local name=$1; shift
  gdal_translate "${cut[@]}" "$@" "$src" "$tmp/$name.tif"
  { printf '\x00'; cat "$tmp/$name.tif"; } > "$out/$name.tif.seed"
}
tif f32-tiles-deflate-fp -co COMPRESS=DEFLATE -co PREDICTOR=3 -co TILED=YES -co BLOCKXSIZE=16 -co BLOCKYSIZE=16
tif f32-strips-lzw -co COMPRESS=LZW -co BLOCKYSIZE=4
tif i16-strips-packbits -ot Int16 -co COMPRESS=PACKBITS
tif f64-strips-none -ot Float64
tif u8-strips-deflate-h -ot Byte -scale -co COMPRESS=DEFLATE -co PREDICTOR=2
tif f32-bigtiff -co BIGTIFF=YES -co COMPRESS=DEFLATE
tif f32-point -mo AREA_OR_POINT=Point
tif f32-wgs84 -a_srs EPSG:4326 -a_ullr 11.0 46.001 11.0012 46.0
tif f32-big-endian -co ENDIANNESS=BIG
# The pond's nodata (-9999) is in the sample; a cut with some of it.
gdal_translate -q -srcwin 148 178 12 10 "$src" "$tmp/pond.tif"
{ printf '\x00'; cat "$tmp/pond.tif"; } > "$out/f32-nodata.tif.seed"
# ESRI ASCII grids: without and with the .prj GDAL writes beside them.
gdal_translate "${cut[@]}" -of AAIGrid "$src" "$tmp/grid.asc"
gdal_translate -q -srcwin 150 180 10 6 -of AAIGrid -co DECIMAL_PRECISION=2 "$src" "$tmp/pond.asc"
gdal_translate -q -srcwin 60 130 5 4 -of AAIGrid -a_srs EPSG:4326 -a_ullr 11.0 46.0004 11.0005 46.0 "$src" "$tmp/wgs84.asc"
for g in grid pond wgs84; do
  { printf '\x01'; cat "$tmp/$g.asc"; } > "$out/$g.asc.seed"
  { printf '\x02'; cat "$tmp/$g.prj"; printf '\x00'; cat "$tmp/$g.asc"; } > "$out/$g-prj.asc.seed"
done
ls -l "$out"
