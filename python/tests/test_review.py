"""Regressions of an outside review of the package (each test names the finding it pins)."""

import json
import os
import pickle
import signal
import threading
import time

import numpy as np
import pytest

import wheelrail as wr

RIGID = {"rigid": {"mass_kg": 600.0}}
HERTZ = {"hertz": {"hertz_constant_n_per_m1_5": 9.41e10}}
DISCRETE = {"discrete": {"track": {}, "position_m": 0.3}}


def interrupt_after(seconds):
    t = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_during_an_array_conversion_is_a_keyboard_interrupt():
    # finding 1: a signal pending while numpy converted an argument became a Rust panic
    a = np.linspace(1, 5000, 5_000_000)
    for delay in (0.0, 0.01, 0.03):
        try:
            t = interrupt_after(delay)
            try:
                wr.a_weighting_db(a)
            finally:
                t.join()
                time.sleep(0.1)  # a signal that came after the call lands here
        except KeyboardInterrupt:
            pass
    # (a PanicException would have failed the test: it is no Exception and no KeyboardInterrupt)


def test_ctrl_c_stops_a_long_receptance_and_sizes_are_bounded():
    # finding 2: Ctrl-C was ignored for the whole of a receptance on a discrete track
    t = interrupt_after(0.3)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        try:
            wr.track_receptance(DISCRETE, np.linspace(1, 5000, 200_000))
        finally:
            t.join()
    assert time.monotonic() - start < 3.0
    with pytest.raises(wr.TooLargeError) as e:
        wr.wheel_receptance(RIGID, np.ones(10_000_001))
    assert e.value.parameter == "freqs_hz"


def test_indices_are_checked_before_they_are_gathered(docs):
    # findings 5 and 6
    sweep = wr.Sweep.from_file(docs / "sweep.json")
    start = time.monotonic()
    with pytest.raises(wr.InvalidInputError, match="indices"):
        sweep.run(range(10**9))
    assert time.monotonic() - start < 1.0
    for bad in ([1.9], "17", np.array([1.7]), [True], [None]):
        with pytest.raises(TypeError, match="indices"):
            sweep.run(bad)
    for bad in ([-1], [len(sweep)], np.array([10**20], dtype=object)):
        with pytest.raises(IndexError, match="indices"):
            sweep.run(bad)
    assert sweep.run(np.array([3, 1], dtype=np.int64)).indices == [3, 1]
    with pytest.raises(wr.InvalidParameterError) as e:
        sweep.run([0], threads=100_000)
    assert e.value.parameter == "threads"


def test_confidence_of_the_bands(docs):
    # finding 7
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["duration_s"] = 0.25
    spec["outputs"] = {"confidence": 0.95}
    b = wr.Scenario(spec).run().bands()
    assert b.low_db is not None and b.confidence == 0.95


def test_errors_name_the_parameter_with_its_path_and_value(docs, tmp_path):
    # finding 8
    spec = json.loads((docs / "scenario.json").read_text())
    for path, value in ((("settings", "preload_n"), 0.0), (("speed_m_per_s",), 0.0)):
        bad = json.loads(json.dumps(spec))
        target = bad
        for k in path[:-1]:
            target = target[k]
        target[path[-1]] = value
        with pytest.raises(wr.InvalidParameterError) as e:
            wr.Scenario(bad)
        assert e.value.parameter == ".".join(path) and e.value.value == value, (e.value.parameter, e.value.value)
    with pytest.raises(wr.WheelrailError) as e:
        wr.wheel_receptance({"rigid": {"mass_kg": -600.0}}, [10.0])
    assert e.value.parameter == "wheel.rigid.mass_kg" and e.value.value == -600.0
    with pytest.raises(wr.WheelrailError) as e:
        wr.Scenario.from_file(tmp_path / "none.json")
    assert e.value.parameter == "path"
    with pytest.raises(wr.WheelrailError) as e:
        wr.Sweep.from_file(tmp_path / "none.json")
    assert e.value.parameter == "path"


def test_python_layer_errors_are_named(docs):
    # findings 9 and 10
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["duration_s"] = 0.25
    spec["outputs"] = {"linear": True, "equivalent_roughness": True}
    run = wr.Scenario(spec).run()
    for name in ("linear_comparison.csv", "equivalent_roughness_wavelength.csv", "nope.csv"):
        with pytest.raises(wr.InvalidInputError) as e:
            run.bands(name)
        assert e.value.parameter == "name"
    with pytest.raises(wr.InvalidInputError):
        run.to_pandas("nope.csv")
    with pytest.raises(wr.InvalidInputError, match="not a CSV"):
        run.table("summary.json")
    assert run.bands("linear_force_bands.csv").reference == "force"


def test_band_arguments_are_named():
    # finding 11
    r = wr.Roughness.paper("moderate", 30.0)
    with pytest.raises(wr.WheelrailError) as e:
        r.to_frequency_bands(30.0, 5000.0, 50.0)
    assert e.value.parameter == "low_hz"
    rb = wr.roughness_bands(r, 30.0, 100, 2000)
    import dataclasses

    with pytest.raises(wr.WheelrailError) as e:
        wr.eq3(RIGID, "standard_fit", HERTZ, 50e3, dataclasses.replace(rb, centre_hz=rb.centre_hz[::-1]))
    assert e.value.parameter == "roughness.centre_hz"
    with pytest.raises(wr.WheelrailError) as e:
        wr.eq3(RIGID, "standard_fit", HERTZ, 50e3, {"centre_hz": rb.centre_hz, "mean_square": rb.mean_square, "reference": 5})
    assert e.value.parameter == "roughness.reference"


def test_settling_is_named_when_it_asks_for_the_samples(docs):
    # finding 12
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["settle_s"] = 1e5
    with pytest.raises(wr.TooLargeError) as e:
        wr.Scenario(spec).run()
    assert e.value.parameter == "settings.settle_s" and e.value.value == 1e5


def test_false_values_stop_and_progress_is_checked(docs):
    # finding 14
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["duration_s"] = 20.0
    spec["outputs"] = {"time_history": False}
    s = wr.Scenario(spec)
    with pytest.raises(wr.CancelledError):
        s.run(progress=lambda *a: np.bool_(False))
    for bad in (5, "x"):
        with pytest.raises(TypeError, match="progress"):
            s.run(progress=bad)


def test_silence_is_an_error_not_minus_infinity():
    # finding 15
    r = wr.Roughness.paper("moderate", 30.0)
    with pytest.raises(wr.InvalidInputError, match="no energy") as e:
        wr.rolling_noise(r, 1e-6, HERTZ, 5e4)
    assert e.value.parameter == "roughness"
    with pytest.raises(wr.InvalidInputError, match="no energy"):
        wr.rolling_noise(wr.Roughness([100.0, 50.0], [1.0, 1.0]), 30.0, HERTZ, 5e4)


def test_roughness_pickles():
    # finding 16
    r = wr.Roughness.paper("moderate", 30.0)
    s = pickle.loads(pickle.dumps(r))
    assert np.array_equal(s.levels_db, r.levels_db) and np.array_equal(s.wavelengths_m, r.wavelengths_m)


def test_numpy_values_in_documents_and_file_names(docs):
    # finding 17
    f = np.array([10.0, 100.0])
    ref = wr.wheel_receptance(RIGID, f)
    for mass in (np.float32(600), np.int64(600), np.float64(600)):
        assert np.array_equal(wr.wheel_receptance({"rigid": {"mass_kg": mass}}, f), ref)
    sweep = json.loads((docs / "sweep.json").read_text())
    sweep["speeds_m_per_s"] = np.array(sweep["speeds_m_per_s"])
    assert len(wr.Sweep(sweep)) == 18
    with pytest.raises(wr.InvalidInputError, match="from_file"):
        wr.Scenario(str(docs / "scenario.json"))


def test_relative_base_dir_is_kept_absolute(docs, tmp_path, monkeypatch):
    # finding 18
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "r.csv").write_text("wavelength_m,level_db\n0.1,10\n0.05,5\n0.02,0\n0.01,-5\n")
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["duration_s"] = 0.25
    spec["excitation"] = {"roughness_csv": {"path": "r.csv", "seed": 1}}
    monkeypatch.chdir(tmp_path)
    s = wr.Scenario(spec, "sub")
    assert os.path.isabs(s.base_dir)
    monkeypatch.chdir(docs)
    assert pickle.loads(pickle.dumps(s)).run().summary["peak_force_n"] > 0
