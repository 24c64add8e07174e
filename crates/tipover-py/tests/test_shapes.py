"""Arrays with the documented shapes and dtypes, and codes within their names."""

import numpy as np
import pytest

import tipover

from conftest import EXAMPLES, ROOT, VEHICLES


@pytest.mark.parametrize("path", VEHICLES + EXAMPLES[:1], ids=lambda p: p.name)
@pytest.mark.parametrize("margins,loads", [(True, False), (False, False), (True, True)])
def test_circle_shapes_and_dtypes(path, margins, loads):
    v = tipover.Vehicle.from_file(path)
    slopes, phis = np.array([0.0, 5.0, 15.0]), np.arange(0.0, 360.0, 45.0)
    r = tipover.circle(v, 7, slopes, phis, margins=margins, loads=loads)
    grid = (3, 8)
    for k in ("si_roll", "si_pitch"):
        assert r[k].shape == grid and r[k].dtype == np.float64
    assert ("roll_margin_deg" in r) == margins
    if margins:
        assert r["roll_margin_deg"].shape == grid and r["roll_margin_deg"].dtype == np.float64
    for k, names in (("roll_edge", tipover.EDGE_NAMES), ("pitch_edge", tipover.EDGE_NAMES),
                     ("support", tipover.SUPPORT_NAMES), ("roll_part", tipover.PART_NAMES)):
        assert r[k].shape == grid and r[k].dtype == np.int8
        assert ((r[k] >= 0) & (r[k] < len(names)) | ~r["ok"]).all()
    assert r["ok"].dtype == np.bool_ and r["ok"].shape == grid
    assert ("loads_n" in r) == loads
    if loads:
        assert r["loads_n"].shape == grid + (4,) and r["ltr"].shape == grid
    # Level ground: 100 % at every position.
    assert np.all(r["si_roll"][0] == 100.0) or not r["ok"][0].all()
    assert isinstance(r["n_failed"], int) and isinstance(r["failures"], list)


def test_a_scalar_and_lists_are_sequences():
    v = tipover.Vehicle.from_file(VEHICLES[0])
    r = tipover.circle(v, 5, 20, [90])
    assert r["si_roll"].shape == (1, 1)
    r = tipover.circle(v, 5, (10, 20), np.array([90], dtype=np.int32))
    assert r["si_roll"].shape == (2, 1)
    r = tipover.circle(v, 5, [], [90.0])
    assert r["si_roll"].shape == (0, 1)


def test_tilt_static_overturn_platform_and_monitor_shapes():
    v = tipover.Vehicle.from_file(VEHICLES[1])
    t = tipover.tilt(v, [0.0, 90.0, 180.0])
    for k in ("heading_deg", "overturn_deg", "first_lift_deg", "stop_deg", "slide_deg", "rolls_away_deg"):
        assert t[k].shape == (3,) and t[k].dtype == np.float64
    for k in ("outcome", "edge", "part", "lift", "first"):
        assert t[k].shape == (3,) and t[k].dtype == np.int8
    s = tipover.static_overturn(v, np.arange(0.0, 360.0, 0.5))
    assert s["overturn_deg"].shape == (720,) and s["edge"].dtype == np.int8
    p = tipover.platform(v, np.arange(0, 50.0, 5.0))
    n = len(p["tilt_deg"])
    assert 1 <= n <= 10 and p["loads_n"].shape == (n, 4) and p["joint_deg"].shape == (n,)
    assert p["outcome"] in ("tip", "rolls-away", "held-by-friction", "stable")
    m = tipover.Monitor(v)
    log = np.zeros((50, 7))
    log[:, 0] = np.arange(50) * 0.01
    log[:, 3] = 9.80665
    out = m.run(log)
    assert out["si"].shape == (50,) and out["level"].dtype == np.int8
    assert len(out["reason"]) == len(out["fault"]) == 50
