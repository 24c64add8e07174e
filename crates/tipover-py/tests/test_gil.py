"""Heavy calls release the GIL: Python code in another thread keeps running
while they work."""

import threading
import time

import numpy as np

import tipover

from conftest import VEHICLES


def longest_python_pause_during(call):
    """Run `call` in a thread while this one counts in a Python loop;
    returns (the call's duration, the longest gap between two turns of the
    loop while it ran). Holding the GIL, a call stops the loop for its whole
    duration (Python cannot switch threads inside a native call)."""
    done = threading.Event()
    span = {}

    def work():
        span["start"] = time.perf_counter()
        call()
        span["end"] = time.perf_counter()
        done.set()

    t = threading.Thread(target=work)
    ticks = []
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
    t.join()
    inside = [x for x in ticks if span["start"] <= x <= span["end"]]
    bounds = [span["start"]] + inside + [span["end"]]
    gaps = np.diff(bounds)
    return span["end"] - span["start"], float(gaps.max()), len(inside)


def test_circle_releases_the_gil():
    v = tipover.Vehicle.from_file(VEHICLES[1])
    slopes, phis = np.arange(0, 40.01, 0.1), np.arange(0, 360, 0.1)
    duration, pause, turns = longest_python_pause_during(lambda: tipover.circle(v, 5, slopes, phis))
    # The call lasts tens of milliseconds at least; the loop kept turning
    # through it (the scheduler may pause it, not for the whole call).
    assert turns > 100, (duration, turns)
    assert pause < 0.5 * duration, (duration, pause)


def test_tilt_releases_the_gil():
    v = tipover.Vehicle.from_file(VEHICLES[1])
    duration, pause, turns = longest_python_pause_during(lambda: tipover.tilt(v, [0.0, 45.0, 90.0, 135.0]))
    assert turns > 100, (duration, turns)
    assert pause < 0.5 * duration, (duration, pause)
