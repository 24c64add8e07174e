"""Does the monitor warn in time on a tilting table?

Replays an IMU log through tipover.Monitor (the same monitor as `tipover
monitor`) and draws the governing stability index and the warning level
over time into a PNG file (headless: matplotlib's Agg backend). The log is
a CSV file with the header t_s,ax,ay,az,gx,gy,gz (s, m/s^2, rad/s) and
optionally speed_m_s and articulation_deg, for example from

    tipover imu-sim --vehicle vehicles/mazzetto2013-articulated.toml --scenario tilt > trace.csv
    python examples/python/monitor_replay.py trace.csv

Without a file, a slow tilt of the table is made here, in numpy.
"""

import argparse
import csv
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tipover  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
G = 9.80665
COLUMNS = ["t_s", "ax", "ay", "az", "gx", "gy", "gz", "speed_m_s", "articulation_deg"]


def read_log(path):
    """The samples of a CSV log, n x 9 (NaN where a value is not given),
    and the true static SI if the log has it (imu-sim's truth)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    get = lambda r, c: float(r[c]) if r.get(c) not in (None, "") else np.nan  # noqa: E731
    data = np.array([[get(r, c) for c in COLUMNS] for r in rows])
    truth = None
    if rows and "true_si_static_roll" in rows[0]:
        truth = np.array([min(get(r, "true_si_static_roll"), get(r, "true_si_static_pitch")) for r in rows])
    return data, truth


def synthetic_log(rate_hz=100.0, seconds=40.0, final_roll_deg=45.0):
    """A still tractor on a table tilted steadily to its right, 7 columns."""
    t = np.arange(0.0, seconds, 1.0 / rate_hz)
    roll = np.radians(final_roll_deg) * t / seconds
    log = np.zeros((len(t), 7))
    log[:, 0] = t
    log[:, 2] = G * np.sin(roll)
    log[:, 3] = G * np.cos(roll)
    log[:, 4] = np.radians(final_roll_deg) / seconds
    return log


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log", nargs="?", help="CSV log (default: a synthetic tilt)")
    ap.add_argument("--vehicle", default=str(ROOT / "vehicles" / "mazzetto2013-articulated.toml"))
    ap.add_argument("--out", default=str(ROOT / "target" / "monitor-replay.png"))
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)

    data, truth = read_log(args.log) if args.log else (synthetic_log(), None)
    result = tipover.Monitor(tipover.Vehicle.from_file(args.vehicle)).run(data)
    t, si, level = result["t_s"], result["si"], result["level"]

    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 4.8), dpi=120,
                                 gridspec_kw={"height_ratios": [3, 1]})
    a1.plot(t, si, label="monitor: governing SI")
    if truth is not None:
        a1.plot(t, truth, "--", label="truth: static SI")
    for y, name in ((50, "caution"), (25, "danger")):
        a1.axhline(y, color="grey", lw=0.8, ls=":")
        a1.text(t[0], y + 1, name, color="grey", fontsize=8)
    a1.set_ylabel("SI (%)")
    a1.legend(loc="lower left")
    a2.step(t, level, where="post")
    a2.set_yticks(range(3), tipover.LEVEL_NAMES)
    a2.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out)

    first = {name: (t[level == k][0] if (level == k).any() else None) for k, name in enumerate(tipover.LEVEL_NAMES)}
    print(f"{len(t)} samples; caution from {first['caution']} s, danger from {first['danger']} s; figure: {out}")
    # The answer: Danger is raised, after Caution, and while the truth (if
    # known) is still above zero: before the tractor tips.
    assert first["danger"] is not None and first["caution"] is not None
    assert first["caution"] <= first["danger"]
    if truth is not None:
        k = int(np.argmax(level == 2))
        assert truth[k] > 0.0, truth[k]
    assert out.stat().st_size > 10_000


if __name__ == "__main__":
    main()
