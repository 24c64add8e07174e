#!/usr/bin/env python3
"""Makes the sample DEM and path of docs/sample-dem (see README.md there).

A synthetic hillside, 400 m x 400 m on 2 m cells, written as an ESRI ASCII
grid and turned into a GeoTIFF by GDAL (gdal_translate): UTM zone 32N
(EPSG:32632), float32, Deflate with the floating-point predictor, 256 x 256
tiles, nodata -9999 (a pond at the foot of the slope has no data).
Run from this folder:  python3 make.py
"""
import math
import subprocess

COLS, ROWS, CELL = 200, 200, 2.0
X0, Y0 = 680_000.0, 5_150_000.0  # lower-left corner, UTM 32N (near Bolzano)


def height(x, y):
    """Height in metres at (x, y) metres from the lower-left corner."""
    z = 300.0 + 0.30 * y                                              # the hillside, rising north, 17 degrees
    z += 22.0 * math.exp(-((x - 260) ** 2 + (y - 170) ** 2) / (2 * 55.0 ** 2))  # a knoll
    z -= 14.0 * math.exp(-(((x - 110) / 35.0) ** 2))                   # a gully running north
    z += 5.0 * math.tanh((y - 310) / 6.0)                              # a terrace scarp
    return z


def main():
    lines = [
        f"ncols {COLS}", f"nrows {ROWS}", f"xllcorner {X0}", f"yllcorner {Y0}",
        f"cellsize {CELL}", "NODATA_value -9999",
    ]
    for r in range(ROWS):
        y = (ROWS - 1 - r + 0.5) * CELL
        row = []
        for c in range(COLS):
            x = (c + 0.5) * CELL
            pond = (x - 330) ** 2 + (y - 30) ** 2 < 18.0 ** 2
            row.append("-9999" if pond else f"{height(x, y):.3f}")
        lines.append(" ".join(row))
    with open("hillside.asc", "w") as f:
        f.write("\n".join(lines) + "\n")
    subprocess.run(
        ["gdal_translate", "-q", "-a_srs", "EPSG:32632", "-ot", "Float32",
         "-co", "COMPRESS=DEFLATE", "-co", "PREDICTOR=3", "-co", "TILED=YES",
         "-co", "BLOCKXSIZE=256", "-co", "BLOCKYSIZE=256",
         "hillside.asc", "hillside.tif"],
        check=True,
    )
    # A route: along the contour below the knoll, a bend up the slope, back
    # across the gully's side, 2 m/s, a point every metre.
    pts = []
    for i in range(0, 300):
        pts.append((X0 + 40 + i, Y0 + 120 + 25 * math.sin(i / 60.0)))
    cx, cy = X0 + 340, pts[-1][1] + 40
    for k in range(1, 64):
        a = -math.pi / 2 + k * math.pi / 63
        pts.append((cx + 40 * math.cos(a), cy + 40 * math.sin(a)))
    for i in range(1, 260):
        pts.append((cx - i, cy + 40 + 0.1 * i))
    with open("hillside-path.csv", "w") as f:
        f.write("x,y,speed_m_s\n")
        for x, y in pts:
            f.write(f"{x:.2f},{y:.2f},2.0\n")


if __name__ == "__main__":
    main()
