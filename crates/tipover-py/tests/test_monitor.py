"""The monitor: one sample at a time and a whole log give the same answers;
a tilting table raises Caution then Danger; bad data is a fault, never an
exception or a NaN."""

import math

import numpy as np

import tipover

from conftest import VEHICLES

G = 9.80665


def tilting_log(n=2000, rate=100.0, final_roll_deg=40.0):
    """A still vehicle on a table tilted slowly about its longitudinal axis
    (right side down): gravity's specific force in body axes."""
    t = np.arange(n) / rate
    roll = np.radians(np.linspace(0.0, final_roll_deg, n))
    log = np.zeros((n, 7))
    log[:, 0] = t
    log[:, 2] = G * np.sin(roll)
    log[:, 3] = G * np.cos(roll)
    log[:, 4] = np.gradient(roll, t)
    return log


def test_run_is_a_sequence_of_updates():
    v = tipover.Vehicle.from_file(VEHICLES[1])
    log = tilting_log()
    a = tipover.Monitor(v).run(log)
    m = tipover.Monitor(v)
    for k, row in enumerate(log):
        o = m.update(row[0], row[1:4], row[4:7])
        assert o.t_s == a["t_s"][k]
        assert tipover.LEVEL_NAMES[a["level"][k]] == o.level
        for name in ("si", "roll_deg", "si_static_roll", "margin_dynamic_pitch_deg"):
            x = getattr(o, name)
            assert (np.isnan(a[name][k]) if x is None else a[name][k] == x), (name, k)
        assert o.reason == a["reason"][k] and o.fault == a["fault"][k]


def test_a_tilting_table_warns_in_order():
    v = tipover.Vehicle.from_file(VEHICLES[1])
    out = tipover.Monitor(v).run(tilting_log())
    levels = out["level"]
    # Caution before Danger, and no return to Safe while the table tilts on.
    first = {name: int(np.argmax(levels == code)) for code, name in enumerate(tipover.LEVEL_NAMES)}
    assert (levels == 2).any() and (levels == 1).any()
    assert first["caution"] < first["danger"]
    assert not (levels[first["danger"]:] == 0).any()
    si = out["si"][~np.isnan(out["si"])]
    assert np.isfinite(si).all() and si[-1] < si[0]


def test_bad_samples_are_faults_and_the_monitor_recovers():
    v = tipover.Vehicle.from_file(VEHICLES[0])
    m = tipover.Monitor(v)
    for k in range(200):
        m.update(k * 0.01, [0.0, 0.0, G], [0.0, 0.0, 0.0])
    bad = m.update(2.0, [math.inf, 0.0, G], [0.0, 0.0, 0.0])
    assert bad.fault is not None and bad.level in tipover.LEVEL_NAMES
    for name in ("si", "roll_deg", "si_rate_per_s", "time_to_danger_s"):
        x = getattr(bad, name)
        assert x is None or math.isfinite(x)
    for k in range(201, 400):
        o = m.update(k * 0.01, [0.0, 0.0, G], [0.0, 0.0, 0.0])
    assert o.fault is None and o.level == "safe"
    again = m.update(o.t_s, [0.0, 0.0, G], [0.0, 0.0, 0.0])
    assert again.reason == "duplicate" and m.duplicates == 1
