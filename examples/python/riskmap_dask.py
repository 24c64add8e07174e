"""A rollover-risk map larger than one machine: the map computed tile by
tile with dask.array.map_overlap, on a dask.distributed cluster.

Each tile is computed with `tipover.riskmap_depth` cells of its
neighbours around it, so every cell sees the terrain under its tractor at
every heading, and the map equals the single-process one bit for bit. The
same code runs on a cluster of many machines: start a scheduler and
workers (`dask scheduler`, `dask worker tcp://...`) and pass its address
to `Client`.

Run: python examples/python/riskmap_dask.py [--workers 2] [--out map.npy]
Needs: pip install ./crates/tipover-py "dask[array]" distributed
"""

import argparse
import pathlib

import dask.array as da
import numpy as np
from dask.distributed import Client, LocalCluster

import tipover

ROOT = pathlib.Path(__file__).resolve().parents[2]


def hillside(rows: int, cols: int, cell: float) -> np.ndarray:
    """A synthetic projected DEM: a slope with a knoll and a gully, m."""
    y, x = np.mgrid[0:rows, 0:cols] * cell
    z = 0.18 * x + 4.0 * np.exp(-((x - 40) ** 2 + (y - 30) ** 2) / 200.0)
    z -= 2.0 * np.exp(-((x - 20) ** 2) / 30.0)
    return z


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--size", type=int, default=40, help="cells per side")
    ap.add_argument("--chunk", type=int, default=20, help="cells per tile side")
    ap.add_argument("--headings", type=int, default=8)
    ap.add_argument("--out", type=pathlib.Path, default=None)
    a = ap.parse_args()

    vehicle = tipover.Vehicle.from_file(ROOT / "docs/sample-dem/tractor-on-tyres.toml")
    cell = 2.0
    heights = hillside(a.size, a.size, cell)

    with LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True) as cluster, Client(cluster):
        tiles = da.from_array(heights, chunks=a.chunk)
        margin = tipover.riskmap_dask(vehicle, tiles, cell, headings=a.headings).compute()

    stands = np.isfinite(margin)
    print(
        f"{a.size} x {a.size} cells in tiles of {a.chunk}, overlap "
        f"{tipover.riskmap_depth(vehicle, cell)} cells: smallest margin "
        f"{np.nanmin(margin):.2f} deg, {stands.sum()} cells with a margin"
    )
    if a.out:
        np.save(a.out, margin)


if __name__ == "__main__":
    main()
