"""Long calls release the GIL and stop on Ctrl-C (KeyboardInterrupt), leaving the module usable."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import amcd

SHORT = dict(rpm_final=100, dt=0.002)
LONG = dict(duration=5e4)  # 1e8 samples, about ten seconds of work unless it stops (under the 2e8 work bound)


def send_sigint_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_stops_a_long_simulation_quickly():
    reference = amcd.simulate(amcd.Case(**SHORT))
    timer = send_sigint_after(0.3)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        amcd.simulate(amcd.Case(**LONG))
    elapsed = time.monotonic() - start
    timer.join()
    assert elapsed < 3.0, f"took {elapsed:.2f} s to stop"
    # Nothing left behind: the next call runs to completion and gives the same numbers.
    again = amcd.simulate(amcd.Case(**SHORT))
    assert again.status == "completed"
    for name in reference.intervals:
        assert np.array_equal(reference.intervals[name], again.intervals[name]), name


def test_ctrl_c_stops_a_campbell_sweep():
    timer = send_sigint_after(0.3)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        amcd.campbell(amcd.Case(), rpm_min=0, rpm_max=3000, rpm_step=0.05, refine=False, threads=1)
    timer.join()
    assert time.monotonic() - start < 3.0
    assert amcd.campbell(amcd.Case(), rpm_min=0, rpm_max=200, rpm_step=100)["points"] == 3


def test_simulate_releases_the_gil():
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        before = counter[0]
        amcd.simulate(amcd.Case(duration=2000))  # about half a second of C++ work
        during = counter[0] - before
    finally:
        stop.set()
        thread.join()
    # With the GIL held for the whole run the counting thread could not run at all.
    assert during > 10000
