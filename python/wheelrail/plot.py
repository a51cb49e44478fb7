"""Figures of results with matplotlib (``pip install "wheelrail[plot]"``).

Every function draws on the ``ax`` given (a new figure's when None) and returns it; the numbers
plotted are the package's, unchanged. Frequency axes are logarithmic with one-third-octave
tick labels; levels carry their reference in the axis label (``dB re 1 N``).
"""

from __future__ import annotations

from typing import Iterable, Optional, Sequence

import numpy as np

from . import Bands, Run

__all__ = [
    "band_spectra",
    "force_history",
    "paper_fig4",
    "paper_fig5",
    "sound_power",
]

_OCTAVE_TICKS = [31.5, 63, 125, 250, 500, 1000, 2000, 4000, 8000]


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    return ax


def _frequency_axis(ax, low: float, high: float) -> None:
    ax.set_xscale("log")
    ticks = [t for t in _OCTAVE_TICKS if low / 1.2 <= t <= high * 1.2]
    ax.set_xticks(ticks)
    ax.set_xticklabels([f"{t:g}" if t < 1000 else f"{t / 1000:g}k" for t in ticks])
    ax.minorticks_off()
    ax.set_xlim(low / 1.12, high * 1.12)
    ax.set_xlabel("Frequency (Hz), one-third-octave band centres")
    ax.grid(True, which="major", alpha=0.3)


def force_history(run: Run, ax=None, preload_n: Optional[float] = None):
    """The contact force of a run against time (kN, from the start of the record), the static
    load dashed and each stretch without contact shaded."""
    ax = _axes(ax)
    rec = run.record()
    t = rec["time_s"]
    # one wheel: force_n; a wheel set: a force column per wheel
    columns = [k for k in rec if k == "force_n" or (k.startswith("force") and k.endswith("_n"))]
    if not columns:
        raise ValueError(f"the run's record has no force column ({', '.join(rec)})")
    for k in columns:
        ax.plot(t, rec[k] / 1e3, lw=0.7, label="contact force" if k == "force_n" else k)
    f = rec[columns[0]]
    w = preload_n if preload_n is not None else float(np.median(f))
    ax.axhline(w / 1e3, ls="--", lw=0.8, color="0.4", label=f"static load {w / 1e3:.3g} kN")
    lost = f <= 0.0
    if lost.any():
        ax.fill_between(t, 0, f.max() / 1e3, where=lost, color="tab:red", alpha=0.15, step="mid",
                        label=f"loss of contact ({100 * lost.mean():.2f} % of the time)")
    ax.set_xlabel("Time from the start of the record (s)")
    ax.set_ylabel("Contact force (kN)")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def band_spectra(
    spectra: Sequence[Bands],
    labels: Optional[Sequence[str]] = None,
    ax=None,
    title: Optional[str] = None,
    intervals: bool = True,
):
    """Band spectra of one reference as lines at the band centres; a spectrum's interval of the
    true level (``low_db``/``high_db``) as a shaded band when it has one."""
    ax = _axes(ax)
    spectra = list(spectra)
    if not spectra:
        raise ValueError("spectra: must hold at least one Bands")
    refs = {s.reference for s in spectra}
    if len(refs) != 1:
        raise ValueError(f"spectra: of different references {sorted(refs)}: plot them apart")
    labels = list(labels) if labels is not None else [None] * len(spectra)
    for s, label in zip(spectra, labels):
        (line,) = ax.plot(s.centre_hz, s.level_db, marker="o", ms=3, label=label)
        if intervals and s.low_db is not None:
            lo = np.where(np.isnan(s.low_db), np.nanmin(s.level_db) - 20, s.low_db)
            ax.fill_between(s.centre_hz, lo, s.high_db, color=line.get_color(), alpha=0.2, lw=0,
                            label=None if label is None else f"{label}: {100 * (s.confidence or 0.9):.0f} % interval")
    low = min(float(np.min(s.centre_hz)) for s in spectra)
    high = max(float(np.max(s.centre_hz)) for s in spectra)
    _frequency_axis(ax, low, high)
    ax.set_ylabel(f"Band level ({spectra[0].reference_label})")
    if title:
        ax.set_title(title)
    if any(labels):
        ax.legend(fontsize="small")
    return ax


def sound_power(noise, ax=None, title: Optional[str] = None):
    """Sound power per component (rail, wheel, sleepers, total; dB re 1 pW) of
    :func:`wheelrail.rolling_noise`'s result or of a run's ``sound_power.csv``
    (:meth:`wheelrail.Run.sound_power`)."""
    ax = _axes(ax)
    if isinstance(noise, dict) and isinstance(noise.get("total"), Bands):
        f = noise["total"].centre_hz
        parts = {k: noise[k].level_db for k in ("rail", "wheel", "sleeper", "total")}
        lwa = noise.get("lwa_db")
    else:
        f = noise["centre_hz"]
        parts = {k: noise[f"{k}_db_re_1pw"] for k in ("rail", "wheel", "sleeper", "total")}
        a = noise["total_dba_re_1pw"]
        lwa = 10 * np.log10(np.nansum(10 ** (a / 10)))
    for k, v in parts.items():
        if np.all(np.isnan(v)):
            continue
        ax.plot(f, v, marker="o", ms=3, lw=2.0 if k == "total" else 1.0, label=k)
    _frequency_axis(ax, float(np.min(f)), float(np.max(f)))
    ax.set_ylabel("Sound power level (dB re 1 pW)")
    ax.set_title(title or (f"L_WA = {lwa:.1f} dB(A) re 1 pW" if lwa is not None else "Sound power"))
    ax.legend(fontsize="small")
    return ax


def paper_fig4(centre_hz: np.ndarray, differences_db: Iterable[np.ndarray], loads_n: Sequence[float], ax=None, title: str = ""):
    """The layout of the paper's Fig. 4: the non-linear minus the linear contact-force band
    levels (dB) per static load, for one roughness case."""
    ax = _axes(ax)
    for d, w in zip(differences_db, loads_n):
        ax.plot(centre_hz, d, marker=".", lw=0.9, label=f"W = {w / 1e3:g} kN")
    ax.axhline(0.0, color="0.3", lw=0.6)
    _frequency_axis(ax, float(np.min(centre_hz)), float(np.max(centre_hz)))
    ax.set_ylabel("Non-linear − linear (dB)")
    ax.set_title(title)
    ax.legend(fontsize="x-small", ncol=2)
    return ax


_CASE_MARKERS = {"moderate": ".", "intermediate": "*", "corrugated": "o", "extreme": "+"}


def paper_fig5(ratio, mean_abs_db, loss_percent, cases, axes=None):
    """The layout of the paper's Fig. 5: (a) the mean absolute band difference (dB) and (b) the
    percentage of time without contact, against ``r_rms/d0``, one marker per roughness case
    (the paper's: · moderate, * intermediate, o corrugated, + extreme)."""
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    ratio, mean_abs_db, loss_percent, cases = map(np.asarray, (ratio, mean_abs_db, loss_percent, cases))
    for case in dict.fromkeys(cases.tolist()):
        m = cases == case
        style = dict(marker=_CASE_MARKERS.get(case, "x"), ls="none", label=case)
        if style["marker"] == "o":
            style["mfc"] = "none"
        axes[0].plot(ratio[m], mean_abs_db[m], **style)
        axes[1].plot(ratio[m], loss_percent[m], **style)
    axes[0].set_ylabel("Mean |non-linear − linear| over the bands (dB)")
    axes[1].set_ylabel("Time without contact (%)")
    for a, tag in zip(axes, "ab"):
        a.set_xlabel("r_rms / d0")
        a.set_title(f"({tag})")
        a.grid(True, alpha=0.3)
        a.legend(fontsize="small")
    return axes
