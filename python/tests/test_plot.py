"""The figures plot the package's numbers, unchanged, with labelled axes."""

import json

import numpy as np
import pytest

import wheelrail as wr

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import wheelrail.plot as wplot  # noqa: E402


@pytest.fixture(scope="module")
def run(docs):
    spec = json.loads((docs / "scenario.json").read_text())
    spec["settings"]["duration_s"] = 0.25
    spec["outputs"] = {"sound": {}}
    return wr.Scenario(spec).run()


def test_force_history(run, tmp_path):
    ax = wplot.force_history(run, preload_n=50e3)
    line = ax.get_lines()[0]
    assert np.array_equal(line.get_xdata(), run.record()["time_s"])
    assert np.array_equal(line.get_ydata(), run.record()["force_n"] / 1e3)
    assert "kN" in ax.get_ylabel() and "s" in ax.get_xlabel()
    ax.figure.savefig(tmp_path / "history.png")
    assert (tmp_path / "history.png").stat().st_size > 1000
    plt.close("all")


def test_band_spectra_with_intervals(run):
    b = run.bands("force_bands.csv")
    assert b.low_db is not None
    ax = wplot.band_spectra([b], labels=["non-linear"])
    assert np.array_equal(ax.get_lines()[0].get_ydata(), b.level_db)
    assert "dB re 1 N" in ax.get_ylabel() and ax.get_xscale() == "log"
    assert len(ax.collections) == 1  # the interval
    with pytest.raises(ValueError, match="different references"):
        wplot.band_spectra([b, wr.roughness_bands(wr.Roughness.paper("moderate", 30.0), 30.0)])
    with pytest.raises(ValueError):
        wplot.band_spectra([])
    plt.close("all")


def test_sound_power_both_forms(run):
    table = run.sound_power()
    ax = wplot.sound_power(table)
    assert np.array_equal(ax.get_lines()[-1].get_ydata(), table["total_db_re_1pw"])
    assert "L_WA" in ax.get_title()
    v = 100 / 3.6
    noise = wr.rolling_noise(wr.Roughness.paper("moderate", v), v, {"hertz": {"hertz_constant_n_per_m1_5": 9.41e10}}, 50e3)
    ax = wplot.sound_power(noise)
    assert f"{noise['lwa_db']:.1f}" in ax.get_title()
    plt.close("all")


def test_paper_layouts():
    f = np.array([50.0, 63.0, 80.0])
    ax = wplot.paper_fig4(f, [np.zeros(3), np.ones(3)], [10e3, 100e3])
    assert len(ax.get_lines()) == 3  # two loads and the zero line
    axes = wplot.paper_fig5([0.1, 0.5], [0.1, 2.0], [0.0, 5.0], ["moderate", "extreme"])
    assert len(axes) == 2 and "r_rms" in axes[0].get_xlabel()
    plt.close("all")
