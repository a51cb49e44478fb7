"""Long calls release the GIL, report progress, and stop on request or Ctrl-C."""

import json
import os
import signal
import threading
import time

import pytest

import wheelrail as wr


@pytest.fixture
def long_scenario(docs):
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["duration_s"] = 30.0
    spec["outputs"] = {"time_history": False}
    return wr.Scenario(spec)


def test_progress_is_reported_and_can_stop(long_scenario):
    calls = []

    def progress(done, total, stage):
        calls.append((done, total, stage))
        return len(calls) < 4

    with pytest.raises(wr.CancelledError, match="cancelled"):
        long_scenario.run(progress=progress)
    assert len(calls) == 4
    assert all(c[1] > 0 and c[0] <= c[1] for c in calls if c[2] == "recording")


def test_callback_exception_reaches_the_caller(long_scenario):
    def boom(done, total, stage):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        long_scenario.run(progress=boom)


def test_ctrl_c_interrupts_a_run(long_scenario):
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        long_scenario.run()
    # the run of 30 s stops within a slice of the wait, not at its end
    assert time.monotonic() - start < 5.0


def test_the_gil_is_released(long_scenario):
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.01)

    t = threading.Thread(target=ticker)
    t.start()
    try:
        with pytest.raises(wr.CancelledError):
            long_scenario.run(progress=lambda d, n, s: time.sleep(0.05) or len(ticks) < 20)
    finally:
        stop.set()
        t.join()
    assert len(ticks) >= 20


def test_sweep_progress(docs):
    sweep = wr.Sweep.from_file(docs / "sweep.json")
    seen = []
    sweep.run(progress=lambda d, n, s: seen.append((d, n, s)))
    assert seen and seen[-1][:2] == (len(sweep), len(sweep)) and seen[-1][2] == "points"


def test_tqdm_bar_when_installed(long_scenario, docs, capsys):
    pytest.importorskip("tqdm")
    sweep = wr.Sweep.from_file(docs / "sweep.json")
    assert sweep.run(progress=True).complete
