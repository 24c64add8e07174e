"""The test-station procedures (``check_*``) against hand formulas, and
their errors (their numbers against the CLI's: test_cli_identical.py)."""

import math

import pytest

import tipover

from conftest import ROOT

EXAMPLE = ROOT / "vehicles" / "examples" / "narrow-track-check.toml"
PIVOT = ROOT / "vehicles" / "examples" / "conventional-pivot.toml"


def test_cog_matches_the_hand_formula():
    r = tipover.check_cog(wheelbase_m=2.0, raised_front_m=0.3, raised_rear_n=12600.0,
                          loaded_radius_m=0.6, level_front_n=8000.0, level_rear_n=12000.0,
                          scale_resolution_n=10.0)
    assert r["forward_m"] == pytest.approx(2.0 * 8000.0 / 20000.0, abs=1e-12)
    theta = math.asin(0.3 / 2.0)
    assert r["height_m"] == pytest.approx(0.6 + 2.0 * 600.0 / (20000.0 * math.tan(theta)), abs=1e-9)
    assert "clause 4" in r["clause"]


def test_cog_per_wheel_gives_the_lateral_position():
    r = tipover.check_cog(2.0, 0.3, 12600.0, 0.6, level_wheels_n=[6500.0, 5500.0, 4200.0, 3800.0],
                          front_track_m=1.0, rear_track_m=1.2)
    # By hand: ((6500 - 5500) 1.2 / 2 + (4200 - 3800) 1.0 / 2) / 20000.
    assert r["left_m"] == pytest.approx((1000 * 0.6 + 400 * 0.5) / 20000.0, abs=1e-9)


def test_missing_inputs_name_the_field_and_the_procedure():
    with pytest.raises(ValueError, match=r"non-continuous rolling.*check\.roll_inertia_kg_m2"):
        tipover.check_rolling(tipover.Vehicle.from_file(PIVOT))
    with pytest.raises(ValueError, match="raised_rear_n"):
        tipover.check_cog(2.0, 0.3, -5.0, 0.6, level_front_n=8000.0, level_rear_n=12000.0)
    with pytest.raises(ValueError, match="level_front_n and level_rear_n"):
        tipover.check_cog(2.0, 0.3, 12600.0, 0.6)
    with pytest.raises(ValueError, match="restitution"):
        tipover.check_rolling(tipover.Vehicle.from_file(EXAMPLE), restitution=2.0)


def test_arguments_are_named_as_python_spells_them():
    v = tipover.Vehicle.from_file(EXAMPLE)
    with pytest.raises(ValueError, match=r"^rear_distance_m: is needed with the rear implement's mass"):
        tipover.check_ballast(v, rear_mass_kg=900.0)
    with pytest.raises(ValueError, match=r"^rear_mass_kg = -5: must be a finite number in \[0, "):
        tipover.check_ballast(v, rear_mass_kg=-5, rear_distance_m=1.0)
    with pytest.raises(ValueError, match=r"^tyre_stiffness\[1\] = 10: "):
        tipover.check_lateral(v, tyre_stiffness=[1e6, 10.0])
    with pytest.raises(ValueError, match=r"^tyre_stiffness: at most 4 values, 5 given"):
        tipover.check_lateral(v, tyre_stiffness=[1e6] * 5)
    with pytest.raises(ValueError, match=r"^threshold_deg = 95: "):
        tipover.check_lateral(v, threshold_deg=95)
    with pytest.raises(ValueError, match=r"^level_wheels_n: four loads are needed"):
        tipover.check_cog(2.0, 0.3, 12600.0, 0.6, level_wheels_n=[1.0, 2.0, 3.0],
                          front_track_m=1.0, rear_track_m=1.0)
    with pytest.raises(ValueError, match=r"^check_cog: the rear axle's load with the front raised"):
        tipover.check_cog(2.0, 0.3, 22600.0, 0.6, 8000.0, 12000.0)
    with pytest.raises(TypeError, match="complex"):
        tipover.check_rolling(v, restitution=0.2 + 0.1j)
    articulated = tipover.Vehicle.from_file(ROOT / "vehicles" / "mazzetto2013-articulated.toml")
    with pytest.raises(ValueError, match="check ballast: ballast and axle loads is not written for articulated"):
        tipover.check_ballast(articulated)
