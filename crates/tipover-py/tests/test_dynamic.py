"""The dynamic model from Python (``tipover.dynamic``, ``tipover.critical``)
against the CLI (``tipover dynamic``), and the arrays' shapes and units."""

import json

import numpy as np
import pytest

import tipover

from conftest import EXAMPLES, ROOT, read_csv

DYNAMIC = ROOT / "vehicles" / "examples" / "conventional-pivot-dynamic.toml"


@pytest.fixture(scope="module")
def vehicle():
    return tipover.Vehicle.from_file(DYNAMIC)


def test_roll_summary_matches_the_cli(cli, vehicle):
    code, out, err = cli("dynamic", "--vehicle", DYNAMIC, "--scenario", "roll", "--summary", "json")
    assert code == 0, err
    expected = json.loads(out)
    r = tipover.dynamic(vehicle, "roll")
    s = r["summary"]
    assert s["roll_frequency_hz"] == pytest.approx(expected["roll_frequency_hz"], abs=1e-5)
    assert s["roll_damping_ratio"] == pytest.approx(expected["roll_damping_ratio"], abs=1e-5)
    for key in ("min_roll_deg", "max_roll_deg", "max_world_roll_deg"):
        assert s[key] == pytest.approx(expected[key], abs=1e-4)
    assert s["overturn"] is False and expected["overturn"] is False
    assert r["notes"] == []


def test_drop_time_series_matches_the_cli(cli, vehicle, tmp_path):
    ts = tmp_path / "ts.csv"
    args = ["--scenario", "drop", "--slope", "10", "--height", "0.06", "--side", "right", "--rate-hz", "200"]
    code, out, err = cli("dynamic", "--vehicle", DYNAMIC, *args, "--output", ts, "--summary", "json")
    assert code == 0, err
    rows = read_csv(ts.read_text())
    r = tipover.dynamic(vehicle, "drop", slope=10, height=0.06, side="right", rate_hz=200)
    n = len(r["t_s"])
    assert n == len(rows)
    assert r["wheel_normal_n"].shape == (n, 4)
    assert r["point_normal_n"].shape == (n, 8)
    assert r["position_m"].shape == (n, 3) and r["imu_specific_force_m_s2"].shape == (n, 3)
    for k in range(0, n, 37):
        row = rows[k]
        assert float(row["t_s"]) == pytest.approx(r["t_s"][k], abs=1e-5)
        assert float(row["roll_deg"]) == pytest.approx(r["roll_deg"][k], abs=1e-5)
        assert float(row["n_rr_n"]) == pytest.approx(r["wheel_normal_n"][k, 1], abs=0.01)
        assert float(row["imu_az"]) == pytest.approx(r["imu_specific_force_m_s2"][k, 2], abs=1e-5)
    # At rest before the ramp the IMU reads 1 g up, the loads carry the weight.
    assert r["imu_specific_force_m_s2"][0] == pytest.approx([0, 0, 9.80665], abs=1e-9)
    assert r["wheel_normal_n"][0].sum() == pytest.approx(950 * 9.80665, rel=1e-12)
    assert r["summary"]["max_roll_deg"] == pytest.approx(json.loads(out)["max_roll_deg"], abs=1e-4)


def test_critical_table_matches_the_cli(cli, vehicle):
    code, out, err = cli(
        "dynamic", "critical", "--vehicle", DYNAMIC, "--scenario", "bump", "--slope", "5:10:5",
        "--speed", "3:5:2", "--format", "json",
    )
    assert code == 0, err
    rows = json.loads(out)
    r = tipover.critical(vehicle, "bump", [5.0, 10.0], [3.0, 5.0])
    assert r["critical_m"].shape == (2, 2)
    for row in rows:
        i = [5.0, 10.0].index(row["slope_deg"])
        j = [3.0, 5.0].index(row["speed_m_s"])
        assert r["critical_m"][i, j] == pytest.approx(row["critical_m"], abs=1e-5)
        assert r["lo_m"][i, j] < r["critical_m"][i, j] < r["hi_m"][i, j]
        assert r["hi_m"][i, j] - r["lo_m"][i, j] <= 0.002 + 1e-12


def test_estimates_come_back_as_notes():
    v = tipover.Vehicle.from_file(ROOT / "vehicles" / "examples" / "conventional-pivot.toml")
    r = tipover.dynamic(v, "roll", duration=1.0)
    assert any("inertia_kg_m2 not given" in n for n in r["notes"])


@pytest.mark.parametrize(
    "kwargs, words",
    [
        (dict(scenario="drop"), "height"),
        (dict(scenario="drop", height=0.1, slope=80), "slope"),
        (dict(scenario="fall", height=0.1), "scenario"),
        (dict(scenario="drop", height=0.1, dt=0.01), "step"),
        (dict(scenario="bump", height=0.1, speed=100), "speed"),
        (dict(scenario="drop", height=0.1, side="up"), "side"),
    ],
)
def test_bad_arguments_are_value_errors(vehicle, kwargs, words):
    with pytest.raises(ValueError, match=words):
        tipover.dynamic(vehicle, **kwargs)


def test_critical_of_a_roll_is_refused(vehicle):
    with pytest.raises(ValueError, match="drop or a bump"):
        tipover.critical(vehicle, "roll", [0.0])
