"""Inputs are validated like the crate's: NaN, wrong shapes, wrong dtypes, absurd sizes and bad
documents raise an exception that names the argument; nothing crashes or returns NaN."""

import json
import math
import pickle

import numpy as np
import pytest

import wheelrail as wr

RIGID = {"rigid": {"mass_kg": 600.0}}
HERTZ = {"hertz": {"hertz_constant_n_per_m1_5": 9.41e10}}
F = np.logspace(1, 4, 7)


def _len(a):
    return len(a) if hasattr(a, "__len__") else 1


def arrays_taking_functions():
    v = 100 / 3.6
    r = wr.Roughness.paper("moderate", v)
    return {
        "freqs_hz": lambda a: wr.wheel_receptance(RIGID, a),
        "freqs_hz ": lambda a: wr.track_receptance("standard_fit", a),
        "freqs_hz  ": lambda a: wr.a_weighting_db(a),
        "wavelengths_m": lambda a: wr.contact_filter_db({"cnossos": {"wheel_diameter_m": 0.92}}, a),
        "distance_m": lambda a: wr.analyse_profile(a, np.zeros(_len(a))),
        "wavelengths_m ": lambda a: wr.Roughness(a, r.levels_db[: _len(a)]),
    }


BAD = {
    "nan": (np.array([1.0, np.nan, 3.0]), wr.WheelrailError),
    "inf": (np.array([1.0, np.inf, 3.0]), wr.WheelrailError),
    "2-D": (np.ones((2, 3)), wr.WheelrailError),
    "complex": (np.array([1 + 1j, 2.0]), TypeError),
    "strings": (np.array(["1", "2"]), TypeError),
    "object": ([1.0, None], TypeError),
    "bool": (np.array([True, False]), TypeError),
    "ragged": ([[1.0], [1.0, 2.0]], (TypeError, ValueError)),
    "scalar": (np.float64(3.0), wr.WheelrailError),
}


@pytest.mark.parametrize("bad", sorted(BAD))
@pytest.mark.parametrize("arg", sorted(arrays_taking_functions()))
def test_bad_arrays_name_the_argument(arg, bad):
    f = arrays_taking_functions()[arg]
    value, kind = BAD[bad]
    with pytest.raises(kind) as e:
        f(value)
    assert arg.strip() in str(e.value)


def test_integer_and_list_inputs_are_numbers():
    a = wr.wheel_receptance(RIGID, [10, 100])
    b = wr.wheel_receptance(RIGID, np.array([10.0, 100.0]))
    assert np.array_equal(a, b)
    assert np.array_equal(wr.wheel_receptance(RIGID, np.array([10, 100], dtype=np.int32)), b)
    assert np.array_equal(wr.wheel_receptance(RIGID, np.array([10, 100], dtype=np.float32)), b)
    # a strided view is read as its values
    assert np.array_equal(wr.wheel_receptance(RIGID, np.array([10.0, 0, 100.0])[::2]), b)


def test_empty_and_non_positive_frequencies():
    assert wr.wheel_receptance(RIGID, []).shape == (0,)
    for f in ([0.0], [-1.0], [1e-300, -0.0]):
        with pytest.raises(wr.InvalidParameterError) as e:
            wr.wheel_receptance(RIGID, f)
        assert e.value.parameter.startswith("freqs_hz[")


def test_model_documents_name_their_path():
    with pytest.raises(wr.WheelrailError) as e:
        wr.wheel_receptance({"rigid": {"mass_kg": -1.0}}, F)
    assert "wheel" in str(e.value) and "mass_kg" in str(e.value)
    for bad in ({"rigid": {"mass_kg": float("nan")}}, {"rigid": {"mass_kg": math.inf}}):
        with pytest.raises(wr.WheelrailError, match="spec|wheel|NaN"):
            wr.wheel_receptance(bad, F)
    with pytest.raises(wr.WheelrailError):
        wr.wheel_receptance({"no_such_wheel": {}}, F)
    with pytest.raises(wr.WheelrailError):
        wr.wheel_receptance(object(), F)
    with pytest.raises(wr.WheelrailError):
        wr.track_receptance("{not json", F)
    with pytest.raises(wr.WheelrailError):
        wr.track_receptance({"discrete": {"track": {}, "position_m": 1e9}}, F)


def test_scenario_errors_are_value_errors_with_the_path(docs):
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["preload_n"] = -5.0
    with pytest.raises(ValueError) as e:
        wr.Scenario(spec)
    assert isinstance(e.value, wr.WheelrailError)
    assert "preload_n" in str(e.value) and e.value.parameter is not None
    spec["settings"]["preload_n"] = float("nan")
    with pytest.raises(wr.WheelrailError):
        wr.Scenario(spec)
    with pytest.raises(wr.WheelrailError):
        wr.Scenario("[1, 2")
    with pytest.raises(wr.WheelrailError):
        wr.Scenario.from_file(docs / "no_such_file.json")


def test_absurd_sizes_are_refused_not_attempted():
    r = wr.Roughness.paper("moderate", 27.8)
    with pytest.raises(wr.WheelrailError):
        r.synthesize(27.8, 20480.0, 10**15, 1)
    with pytest.raises(OverflowError):
        r.synthesize(27.8, 20480.0, -1, 1)
    with pytest.raises(wr.WheelrailError):
        r.synthesize(27.8, float("nan"), 1024, 1)
    with pytest.raises(wr.WheelrailError):
        r.synthesize(27.8, 20480.0, 1024, 1, amplitudes="uniform")
    with pytest.raises(wr.WheelrailError):
        wr.Roughness.paper("smooth", 27.8)
    with pytest.raises(wr.WheelrailError):
        wr.Roughness.paper("moderate", 0.0)


def test_bands_arguments_are_checked():
    v = 27.8
    rb = wr.roughness_bands(wr.Roughness.paper("moderate", v), v, 100, 2000)
    import dataclasses

    for change in (
        {"reference": "force"},
        {"reference": "loudness"},
        {"mean_square": rb.mean_square[:-1]},
        {"mean_square": -rb.mean_square},
        {"mean_square": rb.mean_square * np.nan},
        {"centre_hz": rb.centre_hz * 1.01},
        {"centre_hz": rb.centre_hz[::-1]},
        {"centre_hz": np.array([])},
    ):
        bad = dataclasses.replace(rb, **change)
        with pytest.raises((wr.WheelrailError, TypeError)):
            wr.eq3(RIGID, "standard_fit", HERTZ, 50e3, bad)


def test_pickles_round_trip(docs):
    s = wr.Scenario.from_file(docs / "scenario.json")
    t = pickle.loads(pickle.dumps(s))
    assert t.to_json() == s.to_json() and t.base_dir == s.base_dir
    sw = wr.Sweep.from_file(docs / "sweep.json")
    sw2 = pickle.loads(pickle.dumps(sw))
    assert sw2.fingerprint == sw.fingerprint and len(sw2) == len(sw)
    res = sw.run([0, 5])
    res2 = pickle.loads(pickle.dumps(res))
    assert res2.to_csv() == res.to_csv() and res2.indices == [0, 5]
    with pytest.raises(IndexError):
        sw.run([len(sw)])
    with pytest.raises(wr.WheelrailError):
        sw.run(threads=0)
    other = wr.Sweep(dict(sw.to_dict(), loads_n=[7e4]))
    with pytest.raises(wr.WheelrailError, match="another sweep"):
        wr.SweepResult.concat([res, other.run([0])])
    with pytest.raises(wr.WheelrailError, match="twice"):
        wr.SweepResult.concat([res, res])
    assert not res.complete
