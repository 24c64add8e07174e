"""The region-scale recipe: the risk map tile by tile on a dask.distributed
cluster of two worker processes equals the single-process map bit for
bit (examples/python/riskmap_dask.py)."""

import pathlib
import pickle

import numpy as np
import pytest

import tipover

da = pytest.importorskip("dask.array")
distributed = pytest.importorskip("dask.distributed")

ROOT = pathlib.Path(__file__).resolve().parents[3]
CELL = 2.0


def heights(rows: int = 36, cols: int = 36) -> np.ndarray:
    y, x = np.mgrid[0:rows, 0:cols] * CELL
    z = 0.15 * x + 3.0 * np.exp(-((x - 30) ** 2 + (y - 24) ** 2) / 150.0)
    z[5, 30] = np.nan  # a nodata cell
    return z


@pytest.fixture(scope="module")
def vehicle():
    return tipover.Vehicle.from_file(ROOT / "docs/sample-dem/tractor-on-tyres.toml")


def test_a_vehicle_pickles(vehicle):
    back = pickle.loads(pickle.dumps(vehicle))
    assert back.name == vehicle.name


def test_blocks_with_their_overlap_give_the_whole_map(vehicle):
    """riskmap_block on one block, with riskmap_depth cells around it, gives
    the same cells as on the whole array."""
    z = heights()
    whole = tipover.riskmap_block(vehicle, z, CELL, headings=4)
    d = tipover.riskmap_depth(vehicle, CELL)
    r0, r1, c0, c1 = 10, 20, 12, 24
    part = tipover.riskmap_block(vehicle, z[r0 - d : r1 + d, c0 - d : c1 + d], CELL, headings=4)
    for band in ("margin_deg", "bearing_deg", "si_min", "status"):
        np.testing.assert_array_equal(part[band][d:-d, d:-d], whole[band][r0:r1, c0:c1])
    assert np.isfinite(whole["margin_deg"][r0:r1, c0:c1]).any()


def test_dask_cluster_of_two_processes_equals_one_process(vehicle):
    z = heights()
    single = tipover.riskmap_block(vehicle, z, CELL, headings=4)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster):
        tiles = da.from_array(z, chunks=18)
        for band in ("margin_deg", "status"):
            got = tipover.riskmap_dask(vehicle, tiles, CELL, headings=4, band=band).compute()
            assert got.shape == z.shape
            np.testing.assert_array_equal(got, single[band])
    # Not a trivial map: cells that stand, a nodata cell.
    assert (single["status"] == 0).sum() > 100
    assert single["status"][5, 30] == 2


def test_bad_blocks_are_errors(vehicle):
    with pytest.raises(ValueError, match="2-D"):
        tipover.riskmap_block(vehicle, np.zeros(5), CELL)
    with pytest.raises(ValueError, match="cell_size"):
        tipover.riskmap_block(vehicle, np.zeros((5, 5)), 0.0)
    with pytest.raises(ValueError, match="band"):
        tipover.riskmap_band(vehicle, np.zeros((5, 5)), CELL, band="nope")
