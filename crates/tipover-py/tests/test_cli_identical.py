"""The package against the CLI on the shipped vehicles: the same numbers,
compared as the CLI prints them (its decimals), never against values
copied from either."""

import json
import re

import numpy as np
import pytest

import tipover

from conftest import EXAMPLES, ROOT, VEHICLES, fixed, read_csv, rust_round

ALL = VEHICLES + EXAMPLES


def grid_of(rows):
    """The distinct slopes and positions of a CLI table, as it wrote them
    (so that Python evaluates the very same numbers)."""
    slopes = sorted({float(r["slope_deg"]) for r in rows})
    phis = sorted({float(r["phi_deg"]) for r in rows})
    return slopes, phis


def circle_args(path, radius, slope, phi, *extra):
    return ["circle", "--vehicle", path, "--radius", radius, "--slope", slope, "--phi", phi, *extra]


@pytest.mark.parametrize("path", VEHICLES, ids=lambda p: p.name)
@pytest.mark.parametrize(
    "extra",
    [[], ["--index", "paper"], ["--speed", "3", "--accel", "-1.5"]],
    ids=["physical", "paper", "moving"],
)
def test_circle_rigid_matches_the_cli(cli, path, extra):
    # The stability columns only (the default table also solves the statics
    # core for the loads, which the next test compares).
    columns = ("slope_deg,phi_deg,si_roll,si_pitch,roll_margin_deg,pitch_margin_deg,roll_edge,"
               "pitch_edge,support,roll_part,steer_left_deg,steer_right_deg,articulation_deg")
    code, out, err = cli(*circle_args(path, 5, "0:40:2.5", "0:357:3", *extra, "--columns", columns))
    assert code == 0, err
    rows = read_csv(out)
    slopes, phis = grid_of(rows)
    assert len(slopes) * len(phis) == len(rows) == 17 * 120
    v = tipover.Vehicle.from_file(path)
    index = "paper" if "paper" in extra else "physical"
    speed, accel = (3.0, -1.5) if "--speed" in extra else (0.0, 0.0)
    r = tipover.circle(v, 5, slopes, phis, speed=speed, accel=accel, index=index)
    assert r["n_failed"] == 0 and r["ok"].all()
    si, sj = {s: i for i, s in enumerate(slopes)}, {p: j for j, p in enumerate(phis)}
    for row in rows:
        i, j = si[float(row["slope_deg"])], sj[float(row["phi_deg"])]
        for name in ("si_roll", "si_pitch", "roll_margin_deg", "pitch_margin_deg"):
            assert fixed(r[name][i, j], 4) == row[name], (name, row)
        assert tipover.EDGE_NAMES[r["roll_edge"][i, j]] == row["roll_edge"]
        assert tipover.EDGE_NAMES[r["pitch_edge"][i, j]] == row["pitch_edge"]
        assert tipover.SUPPORT_NAMES[r["support"][i, j]] == row["support"]
        assert tipover.PART_NAMES[r["roll_part"][i, j]] == row["roll_part"]
        for name in ("steer_left_deg", "steer_right_deg", "articulation_deg"):
            assert fixed(r[name], 4) == row[name]


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.name)
def test_circle_with_loads_matches_the_cli_on_every_vehicle(cli, path):
    # Jointed, sprung and liquid-carrying vehicles go through the statics
    # core point by point, in the CLI and here: a small grid.
    code, out, err = cli(*circle_args(path, 6, "0:20:10", "0:270:90", "--speed", "1.5"))
    rows = read_csv(out)
    failed = err.count("warning:")
    assert code == (0 if failed == 0 else 2), err
    v = tipover.Vehicle.from_file(path)
    slopes, phis = [0.0, 10.0, 20.0], [0.0, 90.0, 180.0, 270.0]
    r = tipover.circle(v, 6, slopes, phis, speed=1.5, loads=True)
    assert r["n_failed"] == failed
    assert int(r["ok"].sum()) == len(rows)
    by_point = {(float(row["slope_deg"]), float(row["phi_deg"])): row for row in rows}
    for i, s in enumerate(slopes):
        for j, p in enumerate(phis):
            row = by_point.get((s, p))
            assert (row is not None) == bool(r["ok"][i, j]), (s, p)
            if row is None:
                continue
            for name in ("si_roll", "si_pitch", "roll_margin_deg", "pitch_margin_deg"):
                assert fixed(r[name][i, j], 4) == row[name], (name, row)
            assert tipover.SUPPORT_NAMES[r["support"][i, j]] == row["support"]
            assert tipover.PART_NAMES[r["roll_part"][i, j]] == row["roll_part"]
            if row["ltr"] == "":
                assert np.isnan(r["ltr"][i, j])
                continue
            assert fixed(r["ltr"][i, j], 5) == row["ltr"]
            assert fixed(r["friction_demand"][i, j], 5) == row["friction_demand"]
            for k, name in enumerate(("load_rl_n", "load_rr_n", "load_fl_n", "load_fr_n")):
                assert fixed(r["loads_n"][i, j, k], 1) == row[name]


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.name)
def test_tilt_matches_the_cli(cli, path):
    code, out, err = cli("tilt", "--vehicle", path, "--heading-step", 60, "--friction", 0.6, "--format", "csv")
    assert code == 0, err
    rows = read_csv(out)
    v = tipover.Vehicle.from_file(path)
    headings = [float(r["heading_deg"]) for r in rows]
    t = tipover.tilt(v, headings, friction=0.6)
    assert t["overturn_deg"].shape == (len(rows),)
    for k, row in enumerate(rows):
        for name in ("overturn_deg", "rolls_away_deg", "first_lift_deg", "stop_deg", "slide_deg"):
            x = t[name][k]
            assert (row[name] if row[name] else "nan") == ("nan" if np.isnan(x) else fixed(x, 4)), (name, row)
        assert tipover.OUTCOME_NAMES[t["outcome"][k]] == row["outcome"]
        for name, names in (("edge", tipover.EDGE_NAMES), ("part", tipover.PART_NAMES),
                            ("lift", tipover.TYRE_NAMES), ("first", tipover.FIRST_NAMES)):
            code_ = t[name][k]
            assert (names[code_] if code_ >= 0 else "") == row[name], (name, row)
        one = tipover.overturn(v, headings[k], friction=0.6)
        assert one["outcome"] == row["outcome"]
        assert (fixed(one["overturn_deg"], 4) if one["overturn_deg"] is not None else "") == row["overturn_deg"]


@pytest.mark.parametrize("path", VEHICLES[1:], ids=lambda p: p.name)
def test_static_overturn_is_the_tip_the_cli_reports(cli, path):
    # For a rigid vehicle held on its wheels (the conventional tractor's
    # braked rear axle) `tipover tilt` reports the closed form, which is
    # what the overturn kernel computes. The articulated tractor on open
    # differentials moves on its wheels on the way at some headings, and
    # the continuation's tip is then another one (up to 0.3 degree away).
    code, out, err = cli("tilt", "--vehicle", path, "--heading-step", 15, "--format", "csv")
    assert code == 0, err
    rows = read_csv(out)
    v = tipover.Vehicle.from_file(path)
    s = tipover.static_overturn(v, [float(r["heading_deg"]) for r in rows])
    # Where the continuation has it roll away on its wheels first (open
    # differentials), the closed form of the tip is not what it reports.
    tips = [k for k, row in enumerate(rows) if row["outcome"] == "tip"]
    assert len(tips) >= 4
    for k in tips:
        assert fixed(s["overturn_deg"][k], 4) == rows[k]["overturn_deg"]
        assert tipover.EDGE_NAMES[s["edge"][k]] == rows[k]["edge"]


@pytest.mark.parametrize(
    "path,rotation,plates",
    [
        (EXAMPLES[0], 90, None),
        (EXAMPLES[1], 120, None),
        (EXAMPLES[2], 120, "0,0,0.05,0"),
        (VEHICLES[1], 45, None),
    ],
    ids=lambda x: getattr(x, "name", str(x)),
)
def test_platform_matches_the_cli(cli, path, rotation, plates):
    args = ["platform", "--vehicle", path, "--tilt", "0:60:2.5", "--rotation", rotation, "--format", "csv"]
    if plates:
        args += ["--plates", plates]
    code, out, err = cli(*args)
    assert code == 0, err
    rows = read_csv(out)
    comments = [l for l in out.splitlines() if l.startswith("#")]
    v = tipover.Vehicle.from_file(path)
    p = tipover.platform(v, np.arange(0, 60.0001, 2.5), rotation=rotation,
                         plates=[float(x) for x in plates.split(",")] if plates else None)
    assert len(p["tilt_deg"]) == len(rows)
    for k, row in enumerate(rows):
        assert float(row["tilt_deg"]) == p["tilt_deg"][k]
        for w, name in enumerate(("load_rl_n", "load_rr_n", "load_fl_n", "load_fr_n")):
            assert fixed(p["loads_n"][k, w], 1) == row[name]
        assert fixed(p["joint_deg"][k], 4) == row["joint_deg"]
    events = [f"# {e} {t or ''} at {a:.3f} deg" for e, t, a in p["events"]]
    assert events + [f"# outcome {p['outcome']}"] == comments


@pytest.mark.parametrize("path", VEHICLES, ids=lambda p: p.name)
@pytest.mark.parametrize("scenario", ["tilt", "circle", "bump"])
def test_monitor_run_matches_the_cli(cli, path, scenario):
    code, trace, err = cli("imu-sim", "--vehicle", path, "--scenario", scenario, "--seed", 7)
    assert code == 0, err
    code, out, err = cli("monitor", "--vehicle", path, stdin=trace)
    assert code == 0, err
    want = read_csv(out)
    samples = read_csv(trace)
    cols = ["t_s", "ax", "ay", "az", "gx", "gy", "gz", "speed_m_s", "articulation_deg"]
    data = np.array([[float(s[c]) if s[c] != "" else np.nan for c in cols] for s in samples])
    got = tipover.Monitor(tipover.Vehicle.from_file(path)).run(data)
    assert len(want) == len(samples) == len(got["t_s"])
    numeric = [c for c in want[0] if c not in ("level", "reason", "fault", "degraded")]
    for k, row in enumerate(want):
        for c in numeric:
            x = got[c][k]
            if row[c] == "":
                assert np.isnan(x), (c, k)
            else:
                # The CLI writes round(x, 3) (t_s as read).
                assert float(row[c]) == (x if c == "t_s" else rust_round(x, 3)), (c, k, row[c], x)
        assert tipover.LEVEL_NAMES[got["level"][k]] == row["level"]
        assert tipover.REASON_NAMES[got["reason"][k]] == row["reason"]
        name = lambda code, names: names[code] if code >= 0 else ""
        assert name(got["fault"][k], tipover.FAULT_NAMES) == row["fault"]
        assert name(got["degraded"][k], tipover.DEGRADED_NAMES) == row["degraded"]


# The test-station procedures (`tipover check`): the CLI's JSON against the
# package's dictionary, entry by entry.
CHECK = ROOT / "vehicles" / "examples" / "narrow-track-check.toml"
PIVOT = ROOT / "vehicles" / "examples" / "conventional-pivot.toml"
ARTICULATED = ROOT / "vehicles" / "mazzetto2013-articulated.toml"
MEASURE = ROOT / "docs" / "check" / "axle-weighing.toml"

# The decimals of each number the CLI's JSON rounds; every other number is
# an input, printed as given.
CHECK_DECIMALS = {
    "mass_kg": 3, "forward_m": 6, "forward_sd_m": 6, "left_m": 6, "left_sd_m": 6, "height_m": 6,
    "height_sd_m": 6, "lift_deg": 3, "lift_for_max_sd_m": 6,
    "unladen_mass_kg": 3, "unladen_front_axle_kg": 3, "distance_m": 4, "carried_kg": 3,
    "front_axle_share": 6, "min_front_ballast_kg": 3, "min_rear_ballast_kg": 3,
    "front_axle_kg": 3, "rear_axle_kg": 3, "total_kg": 3, "actual_kg": 3, "limit_kg": 3,
    "angle_deg": 3, "iso_16231_2_soa_deg": 3, "difference_deg": 3, "difference_percent": 2,
    "change_percent": 2,
    "start_roll_deg": 3, "roll_deg": 3, "omega_before_rad_s": 5, "omega_after_rad_s": 5,
    "energy_before_j": 3, "energy_after_j": 3, "energy_margin_j": 3,
}


def as_python_spells_it(note):
    """A CLI note with its flags (`--front-ballast-distance-m`) spelled as
    the package's keywords (`front_ballast_distance_m`)."""
    return re.sub(r"--([a-z][a-z-]*)", lambda m: m.group(1).replace("-", "_"), note)


def same_entries(py, cli, key="", where="report"):
    """Every entry of the CLI's JSON is in the package's dictionary, and no
    other: words, flags and None equal; numbers as the CLI rounds them."""
    if isinstance(cli, dict):
        assert isinstance(py, dict) and set(py) == set(cli), (where, set(py) ^ set(cli))
        for k in cli:
            same_entries(py[k], cli[k], k, f"{where}.{k}")
    elif isinstance(cli, list):
        assert isinstance(py, list) and len(py) == len(cli), (where, py, cli)
        for i, (a, b) in enumerate(zip(py, cli)):
            if key == "notes":
                assert a == as_python_spells_it(b), (where, a, b)
            else:
                same_entries(a, b, key, f"{where}[{i}]")
    elif isinstance(cli, bool) or cli is None or isinstance(cli, str):
        assert py == cli, (where, py, cli)
    else:
        assert isinstance(py, float), (where, py)
        want = rust_round(py, CHECK_DECIMALS[key]) if key in CHECK_DECIMALS else py
        assert want == cli, (where, py, cli)


COG = dict(wheelbase_m=2.0, raised_front_m=0.3, raised_rear_n=12600.0, loaded_radius_m=0.6)
COG_FLAGS = ["--wheelbase-m", 2.0, "--raised-front-m", 0.3, "--raised-rear-n", 12600,
             "--loaded-radius-m", 0.6]
CHECK_CASES = [
    ("cog-axles", ["cog", *COG_FLAGS, "--level-front-n", 8000, "--level-rear-n", 12000,
                   "--scale-resolution-n", 10],
     lambda: tipover.check_cog(**COG, level_front_n=8000.0, level_rear_n=12000.0,
                               scale_resolution_n=10.0)),
    ("cog-small-lift", ["cog", "--wheelbase-m", 2.0, "--raised-front-m", 0.05, "--raised-rear-n",
                        12100, "--loaded-radius-m", 0.6, "--level-front-n", 8000,
                        "--level-rear-n", 12000, "--scale-resolution-n", 50, "--lift-sd-m", 0.001],
     lambda: tipover.check_cog(2.0, 0.05, 12100.0, 0.6, 8000.0, 12000.0, scale_resolution_n=50.0,
                               lift_sd_m=0.001)),
    ("cog-wheels", ["cog", *COG_FLAGS, "--level-wheels-n", "6500,5500,4200,3800",
                    "--front-track-m", 1.0, "--rear-track-m", 1.2, "--front-loaded-radius-m", 0.45],
     lambda: tipover.check_cog(**COG, level_wheels_n=[6500.0, 5500.0, 4200.0, 3800.0],
                               front_track_m=1.0, rear_track_m=1.2, front_loaded_radius_m=0.45)),
    ("cog-measure", ["cog", "--measure", MEASURE], "measure"),
    ("ballast-flags", ["ballast", "--vehicle", CHECK, "--rear-mass-kg", 900, "--rear-distance-m", 1.2,
                       "--front-ballast-distance-m", 0.6],
     lambda: tipover.check_ballast(tipover.Vehicle.from_file(CHECK), rear_mass_kg=900.0,
                                   rear_distance_m=1.2, front_ballast_distance_m=0.6)),
    ("ballast-file", ["ballast", "--vehicle", CHECK],
     lambda: tipover.check_ballast(tipover.Vehicle.from_file(CHECK))),
    ("ballast-front", ["ballast", "--vehicle", CHECK, "--front-mass-kg", 400, "--front-distance-m", 1.0,
                       "--rear-ballast-distance-m", 0.8],
     lambda: tipover.check_ballast(tipover.Vehicle.from_file(CHECK), front_mass_kg=400.0,
                                   front_distance_m=1.0, rear_ballast_distance_m=0.8)),
    ("ballast-no-limits", ["ballast", "--vehicle", PIVOT],
     lambda: tipover.check_ballast(tipover.Vehicle.from_file(PIVOT))),
    ("lateral", ["lateral", "--vehicle", CHECK],
     lambda: tipover.check_lateral(tipover.Vehicle.from_file(CHECK))),
    ("lateral-pivot", ["lateral", "--vehicle", PIVOT, "--threshold-deg", 45, "--tyre-stiffness", "3e5"],
     lambda: tipover.check_lateral(tipover.Vehicle.from_file(PIVOT), 45.0, [3e5])),
    ("lateral-articulated", ["lateral", "--vehicle", ARTICULATED, "--tyre-stiffness", "none"],
     lambda: tipover.check_lateral(tipover.Vehicle.from_file(ARTICULATED), tyre_stiffness=[])),
    ("rolling", ["rolling", "--vehicle", CHECK],
     lambda: tipover.check_rolling(tipover.Vehicle.from_file(CHECK))),
    ("rolling-settings", ["rolling", "--vehicle", CHECK, "--restitution", 0.5, "--allowance-m", 0.1],
     lambda: tipover.check_rolling(tipover.Vehicle.from_file(CHECK), restitution=0.5, allowance_m=0.1)),
]


def measured():
    """`check_cog` on the measurement file's values, read here."""
    tomllib = pytest.importorskip("tomllib")
    m = tomllib.loads(MEASURE.read_text())
    lv, up = m["level"], m["raised"]
    return tipover.check_cog(
        m["wheelbase_m"], up["front_m"], up["rear_n"], m["loaded_radius_m"],
        front_loaded_radius_m=m.get("front_loaded_radius_m"),
        level_wheels_n=[lv["rear_left_n"], lv["rear_right_n"], lv["front_left_n"], lv["front_right_n"]],
        front_track_m=lv["front_track_m"], rear_track_m=lv["rear_track_m"],
        scale_resolution_n=m["scale_resolution_n"], lift_sd_m=m["lift_sd_m"])


@pytest.mark.parametrize("name,args,call", CHECK_CASES, ids=[c[0] for c in CHECK_CASES])
def test_check_matches_the_cli(cli, name, args, call):
    code, out, err = cli("check", *args, "--format", "json")
    assert code in (0, 1), err
    want = json.loads(out)
    got = measured() if call == "measure" else call()
    same_entries(got, want)
    # The exit code is the verdict; the warnings on stderr are the notes.
    assert code == (1 if got["verdict"] == "fail" else 0)
    assert err.count("warning:") == len(got["notes"])
