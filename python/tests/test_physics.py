"""Physics through the package, against closed forms and the crate's own identities."""

import numpy as np
import pytest

import wheelrail as wr

RIGID = {"rigid": {"mass_kg": 600.0}}
HERTZ = {"hertz": {"hertz_constant_n_per_m1_5": 9.41e10}}


def test_rigid_wheel_is_a_mass():
    f = np.logspace(0, 4, 50)
    a = wr.wheel_receptance(RIGID, f)
    assert np.allclose(a, -1.0 / (600.0 * (2 * np.pi * f) ** 2), rtol=1e-12, atol=0)


def test_tracks_are_passive():
    f = np.logspace(1, np.log10(5000), 200)
    for track in ("standard_fit", {"timoshenko": {}}):
        a = wr.track_receptance(track, f)
        assert np.all(np.isfinite(a)) and np.all(a.imag <= 0)


def test_eq3_then_equivalent_roughness_is_identity():
    v = 100 / 3.6
    rb = wr.roughness_bands(wr.Roughness.paper("corrugated", v), v, 50, 5000)
    out = wr.eq3(RIGID, "standard_fit", HERTZ, 50e3, rb)
    assert out["force"].reference == "force" and out["wheel"].reference == "displacement"
    back = wr.equivalent_roughness(out["force"], RIGID, "standard_fit", HERTZ, 50e3)
    assert np.max(np.abs(back.level_db - rb.level_db)) < 1e-9


def test_eq3_at_low_frequency_follows_the_roughness():
    # far below the contact resonance the wheel follows the roughness: the force of a rigid
    # wheel is the mass times the acceleration, F = m ω² r (track and contact stiff by comparison)
    v = 30.0
    rb = wr.roughness_bands(wr.Roughness.paper("moderate", v), v, 20, 40)
    out = wr.eq3({"rigid": {"mass_kg": 1.0}}, "standard_fit", HERTZ, 50e3, rb)
    expected = rb.level_db + 20 * np.log10((2 * np.pi * rb.centre_hz) ** 2 * 1.0 * 1e-6)
    assert np.max(np.abs(out["force"].level_db - expected)) < 0.5


def test_synthesis_has_the_paper_rms():
    v = 100 / 3.6
    r = wr.Roughness.paper("moderate", v)
    assert abs(r.rms_m(v, 250, 5000) - 7.6e-6) < 1e-12
    h = r.synthesize(v, 20480.0, 20480, 7)
    assert h.shape == (20480,) and np.all(np.isfinite(h))
    assert np.array_equal(h, r.synthesize(v, 20480.0, 20480, 7))
    assert not np.array_equal(h, r.synthesize(v, 20480.0, 20480, 8))


def test_contact_filter_attenuates_short_wavelengths():
    w = np.array([0.5, 0.1, 0.03, 0.01, 0.003])
    a, text = wr.contact_filter_db({"cnossos": {"wheel_diameter_m": 0.92}}, w, 50e3)
    assert "CNOSSOS" in text and np.all(a <= 0) and np.all(np.diff(a) <= 0)
    none, text = wr.contact_filter_db("none", w)
    assert np.all(none == 0) and text == "no contact filter"


def test_rolling_noise_adds_up_and_filters():
    v = 100 / 3.6
    r = wr.Roughness.paper("moderate", v)
    plain = wr.rolling_noise(r, v, HERTZ, 50e3)
    total = plain["rail"].mean_square + plain["wheel"].mean_square + plain["sleeper"].mean_square
    assert np.allclose(plain["total"].mean_square, total, rtol=1e-12)
    a = wr.a_weighting_db(plain["total"].centre_hz)
    lwa = 10 * np.log10(np.sum(plain["total"].mean_square / 1e-12 * 10 ** (a / 10)))
    assert abs(lwa - plain["lwa_db"]) < 1e-9
    filtered = wr.rolling_noise(r, v, HERTZ, 50e3, sound={"filter": {"cnossos": {"wheel_diameter_m": 0.92}}})
    assert filtered["lwa_db"] < plain["lwa_db"] and "CNOSSOS" in filtered["contact_filter"]


def test_roughness_spectrum_round_trips():
    r = wr.Roughness.paper("intermediate", 20.0)
    s = wr.Roughness(r.wavelengths_m, r.levels_db)
    assert np.array_equal(s.levels_db, r.levels_db)
    assert wr.Roughness.iso3095_limit().levels_db.size > 0
    assert wr.Roughness.cnossos_wheel("disc").levels_db.size > 0
    with pytest.raises(wr.WheelrailError):
        wr.Roughness.cnossos_wheel("drum")


def test_small_roughness_nonlinear_equals_linear(docs):
    # the Hertzian and the linearised contact agree where the roughness is small against the
    # static compression: the force fluctuation differs by O(r/d0) relatively
    import json

    spec = json.loads((docs / "scenario.json").read_text())
    spec["excitation"] = {"sinusoid": {"amplitude_m": 1e-9, "frequency_hz": 500.0}}
    spec["settings"]["duration_s"] = 0.1
    spec["outputs"] = {}
    w = spec["settings"]["preload_n"]
    nl = wr.Scenario(spec).run().record()["force_n"]
    spec["linearise_contact"] = True
    lin = wr.Scenario(spec).run().record()["force_n"]
    d0 = (w / 9.41e10) ** (2 / 3)
    ratio = 1e-9 / d0
    assert np.max(np.abs((nl - w) - (lin - w))) < 3 * ratio * np.max(np.abs(lin - w))
    assert np.max(np.abs(lin - w)) > 0
