"""wheelrail: wheel/rail interaction forces and rolling/impact noise.

A thin Python layer over the Rust crate ``wheelrail`` (no physics is computed in Python):
the non-linear Hertzian contact, loss of contact, wheel flats and rail joints in the time
domain, the linear frequency-domain coupling (paper eq. 3), and the hybrid equivalent-roughness
method for sound power.

Conventions (as the crate's): SI units (N, m, s, kg, Hz); displacements positive downwards;
roughness positive for an indentation; harmonic time dependence ``e^{iωt}`` (a passive
receptance has ``Im α ≤ 0``); levels in dB re 1 N (force), 1 µm (displacement, roughness),
1 pW (sound power); one-third-octave bands of IEC 61260-1.

Quick start::

    import wheelrail as wr
    run = wr.Scenario.from_file("docs/scenario.json").run()
    run.summary["peak_force_n"]
    rec = run.record()                      # numpy arrays: time_s, force_n, ...
    bands = run.bands("force_bands.csv")    # wheelrail.Bands with intervals
    sweep = wr.Sweep.from_file("docs/sweep.json").run()
    sweep.to_pandas()

Errors of the crate are raised as subclasses of :class:`WheelrailError` (a ``ValueError``)
whose ``parameter`` names the offending parameter or document path and ``value`` the
rejected number. Long calls release the GIL, take a ``progress`` callback (or ``True`` for a
tqdm bar when tqdm is installed) and stop on Ctrl-C with ``KeyboardInterrupt``.
"""

from __future__ import annotations

import dataclasses
import io
import os
from typing import Any, Callable, Dict, Optional, Union

import numpy as np

from . import _wheelrail
from ._wheelrail import (  # noqa: F401  (re-exported)
    CancelledError,
    FitFailedError,
    InvalidInputError,
    InvalidParameterError,
    Roughness,
    ScenarioError,
    SolverError,
    TooLargeError,
    WheelrailError,
    a_weighting_db,
    contact_filter_db,
    track_receptance,
    wheel_receptance,
)

__version__ = _wheelrail.__version__

__all__ = [
    "Bands",
    "CancelledError",
    "FitFailedError",
    "InvalidInputError",
    "InvalidParameterError",
    "Roughness",
    "Run",
    "Scenario",
    "ScenarioError",
    "SolverError",
    "Sweep",
    "SweepResult",
    "TooLargeError",
    "WheelrailError",
    "a_weighting_db",
    "analyse_profile",
    "contact_filter_db",
    "eq3",
    "equivalent_roughness",
    "rolling_noise",
    "track_receptance",
    "wheel_receptance",
]

Progress = Union[None, bool, Callable[[int, int, str], Any]]

_REFERENCE_LABEL = {
    "force": "dB re 1 N",
    "displacement": "dB re 1 µm",
    "velocity": "dB re 1e-9 m/s",
    "sound_power": "dB re 1 pW",
}

_SUFFIX_REFERENCE = {
    "re_1n": "force",
    "re_1um": "displacement",
    "re_1nm_per_s": "velocity",
    "re_1pw": "sound_power",
}


@dataclasses.dataclass(frozen=True)
class Bands:
    """A one-third-octave band spectrum.

    ``centre_hz``: mid-band frequencies (Hz); ``nominal_hz``: their nominal labels;
    ``level_db``: band levels re the ``reference`` (NaN for a band without energy, whose
    ``mean_square`` is 0); ``mean_square``: in N², m², m²/s² or W; ``reference``: ``force``,
    ``displacement``, ``velocity`` or ``sound_power``; ``low_db``/``high_db``: the interval of
    the true level at ``confidence`` (None when the result carries none; a NaN end is open).
    """

    centre_hz: np.ndarray
    nominal_hz: np.ndarray
    level_db: np.ndarray
    mean_square: np.ndarray
    reference: str
    low_db: Optional[np.ndarray] = None
    high_db: Optional[np.ndarray] = None
    confidence: Optional[float] = None

    @property
    def reference_label(self) -> str:
        """The level's reference as a label, e.g. ``dB re 1 N``."""
        return _REFERENCE_LABEL[self.reference]

    def __len__(self) -> int:
        return len(self.centre_hz)

    def to_pandas(self):
        """The bands as a pandas DataFrame (one row per band)."""
        import pandas as pd

        cols = {
            "centre_hz": self.centre_hz,
            "nominal_hz": self.nominal_hz,
            "level_db": self.level_db,
            "mean_square": self.mean_square,
        }
        if self.low_db is not None:
            cols["low_db"] = self.low_db
            cols["high_db"] = self.high_db
        return pd.DataFrame(cols)


def _read_csv(text: str):
    """A CSV text as a DataFrame, its numbers read exactly (pandas before 3.0 reads them
    exactly only with ``float_precision="round_trip"``, pandas 3 by default), ``#`` lines
    skipped."""
    import pandas as pd

    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    return pd.read_csv(io.StringIO(text), comment="#", **exact)


def _is_band_file(text: str) -> bool:
    header = next((line for line in text.splitlines() if not line.startswith("#")), "")
    cols = header.split(",")
    return "centre_hz" in cols and any(c.startswith("level_db_") for c in cols) and any(
        c.startswith("mean_square_") for c in cols
    )


def _find_confidence(doc: Any) -> Optional[float]:
    """The confidence of the intervals a summary states (its first ``confidence`` field)."""
    if isinstance(doc, dict):
        if isinstance(doc.get("confidence"), float):
            return doc["confidence"]
        for v in doc.values():
            c = _find_confidence(v)
            if c is not None:
                return c
    return None


def _bands(d: Dict[str, Any]) -> Bands:
    return Bands(**d)


def _input_error(name: str, reason: str) -> "InvalidInputError":
    """An :class:`InvalidInputError` of the Python layer, named as the crate's are."""
    e = InvalidInputError(f"invalid input `{name}`: {reason}")
    e.parameter, e.value = name, None
    return e


def _progress(progress: Progress, what: str) -> Optional[Callable[[int, int, str], Any]]:
    """The callback for ``progress``: itself, or a tqdm bar for ``True`` (None when tqdm is not
    installed)."""
    if progress is None or progress is False:
        return None
    if callable(progress):
        return progress
    if progress is not True:
        e = TypeError(
            f"`progress`: expected None, True, False or a callable (done, total, stage), got {type(progress).__name__}"
        )
        e.parameter = "progress"
        raise e
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    bar = tqdm(desc=what, unit="step", leave=False)

    def update(done: int, total: int, stage: str) -> None:
        if bar.total != total:
            bar.reset(total=total)
        bar.set_description(f"{what}: {stage}", refresh=False)
        bar.n = done
        bar.refresh()
        if total and done >= total and stage in ("recording", "points"):
            bar.close()

    return update


class _Document:
    """What a scenario and a sweep share: made from a dict, a JSON text or a file; their JSON;
    the folder relative paths are read from; pickling (through the extension's own)."""

    __slots__ = ("_inner",)
    _extension: Any = None

    def __init__(self, spec: Union[str, Dict[str, Any]], base_dir: Optional[str] = None):
        self._inner = self._extension(spec, base_dir)

    @classmethod
    def _wrap(cls, inner):
        s = cls.__new__(cls)
        s._inner = inner
        return s

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]):
        """Reads a document file; relative paths in it are taken from its folder."""
        return cls._wrap(cls._extension.from_file(os.fspath(path)))

    @property
    def base_dir(self) -> Optional[str]:
        """The folder relative file paths are taken from (absolute; None: the working
        directory)."""
        return self._inner.base_dir

    def to_json(self) -> str:
        """The document as JSON text (numbers read back exactly)."""
        return self._inner.to_json()

    def to_dict(self) -> Dict[str, Any]:
        """The document as plain data, every default filled in."""
        return self._inner.to_dict()

    def __reduce__(self):
        return (self._wrap, (self._inner,))

    def __repr__(self) -> str:
        return repr(self._inner)


class Scenario(_Document):
    """A complete run described by the JSON scenario format (``docs/scenario.md``).

    ``Scenario(spec, base_dir=None)``: ``spec`` is a dict (plain data) or a JSON text;
    relative file paths in it are taken from ``base_dir`` (default: the working directory).
    ``Scenario.from_file(path)`` reads a file. Invalid documents raise :class:`ScenarioError`
    or :class:`InvalidParameterError` naming the field's path.
    """

    __slots__ = ()
    _extension = _wheelrail.Scenario

    @property
    def kind(self) -> str:
        """``single``, ``ensemble``, ``wheel_set`` or ``lateral``."""
        return self._inner.kind

    def run(self, progress: Progress = None) -> "Run":
        """Runs the scenario's configuration (one wheel, an ensemble, a wheel set or a lateral
        run) with the GIL released. ``progress``: a callable ``(done, total, stage)`` (return
        a false value other than None to stop), or ``True`` for a tqdm bar. Ctrl-C raises
        ``KeyboardInterrupt``. A Run is not picklable: send the Scenario (it pickles) or the
        run's ``files()``."""
        return Run(self._inner.run(_progress(progress, "run")))


class Run:
    """A finished scenario run: what ``wheelrail run`` writes, as Python objects."""

    __slots__ = ("_inner",)

    def __init__(self, inner: "_wheelrail.Run"):
        self._inner = inner

    @property
    def kind(self) -> str:
        """``single``, ``ensemble``, ``wheel_set`` or ``lateral``."""
        return self._inner.kind

    @property
    def summary(self) -> Dict[str, Any]:
        """``summary.json`` as a dict."""
        return self._inner.summary

    @property
    def diagnostics(self) -> list:
        """The run's warnings, as sentences."""
        return self._inner.diagnostics

    def diagnostics_data(self) -> list:
        """The run's warnings as plain data."""
        return self._inner.diagnostics_data()

    def report(self) -> list:
        """The lines ``wheelrail run`` prints."""
        return self._inner.report()

    def files(self) -> Dict[str, str]:
        """The files ``wheelrail run`` writes, name → text (the same bytes)."""
        return self._inner.files()

    def write(self, folder: Union[str, "os.PathLike[str]"]) -> list:
        """Writes :meth:`files` into ``folder`` (made if missing); returns the paths written."""
        folder = os.fspath(folder)
        os.makedirs(folder, exist_ok=True)
        written = []
        for name, text in self.files().items():
            path = os.path.join(folder, name)
            with open(path, "w", encoding="utf-8", newline="") as f:
                f.write(text)
            written.append(path)
        return written

    def record(self) -> Dict[str, np.ndarray]:
        """The time history, column → numpy array (``time_s`` from the start of the record,
        ``force_n``, ``compression_m``, ``wheel_displacement_m``, ``rail_displacement_m``,
        ``excitation_m``, ``run_time_s`` for one wheel)."""
        return self._inner.record()

    def table(self, name: str) -> Dict[str, np.ndarray]:
        """A CSV file of :meth:`files` as columns (an empty field is NaN)."""
        return self._inner.table(name)

    def to_pandas(self, name: str = "time_history.csv"):
        """A CSV file of :meth:`files` as a pandas DataFrame, read exactly
        (its ``#`` comment lines, e.g. the contact filter of ``sound_power.csv``, left
        out)."""
        return _read_csv(self._inner.csv_text(name))

    def bands(self, name: str = "force_bands.csv") -> Bands:
        """A band file of the run (``force_bands.csv``, ``linear_force_bands.csv``,
        ``equivalent_roughness.csv``, ``force_bands_wheel_0.csv`` …) as :class:`Bands`, with its
        interval columns when it has them."""
        t = self.table(name)
        level = [k for k in t if k.startswith("level_db_")]
        ms = [k for k in t if k.startswith("mean_square_")]
        if not level or not ms or "centre_hz" not in t:
            bands = [
                n
                for n in self._inner.file_names()
                if n.endswith(".csv") and _is_band_file(self._inner.csv_text(n))
            ]
            raise _input_error(
                "name",
                f"`{name}` is not a band file with levels and mean squares (those of this run: "
                f"{', '.join(bands) or 'none'}; read any CSV with table())",
            )
        suffix = level[0][len("level_db_"):]
        ms = ms[0]
        low, high = t.get(f"low_db_{suffix}"), t.get(f"high_db_{suffix}")
        conf = _find_confidence(self.summary) if low is not None else None
        return Bands(
            centre_hz=t["centre_hz"],
            nominal_hz=t["nominal_hz"],
            level_db=t[level[0]],
            mean_square=t[ms],
            reference=_SUFFIX_REFERENCE[suffix],
            low_db=low,
            high_db=high,
            confidence=conf,
        )

    def sound_power(self) -> Optional[Dict[str, Any]]:
        """``sound_power.csv`` as a dict of numpy columns (per component, dB re 1 pW), or None
        when the run computed no sound."""
        if "sound_power.csv" not in self._inner.file_names():
            return None
        return self.table("sound_power.csv")

    def __repr__(self) -> str:
        return repr(self._inner)


class Sweep(_Document):
    """A scenario run over speeds × loads × roughness seeds (``docs/scenario.md``, sweeps).

    ``Sweep(spec, base_dir=None)`` from a dict or JSON text; ``Sweep.from_file(path)``. A
    sweep pickles (its JSON and base folder), so it can be sent to Dask workers
    (:mod:`wheelrail.dask`).
    """

    __slots__ = ()
    _extension = _wheelrail.Sweep

    def __len__(self) -> int:
        return len(self._inner)

    @property
    def fingerprint(self) -> str:
        """16 hex digits that tell sweeps apart (in the first line of ``sweep.csv``)."""
        return self._inner.fingerprint

    def shard(self, k: int, n: int) -> list:
        """The indices of shard ``k`` of ``n`` (``i % n == k``), as ``wheelrail sweep --shard``."""
        return self._inner.shard(k, n)

    def scenario_at(self, index: int):
        """The scenario of point ``index`` and its roughness seed (None: not seeded)."""
        inner, seed = self._inner.scenario_at(index)
        return Scenario._wrap(inner), seed

    def run(self, indices=None, progress: Progress = None, threads: Optional[int] = None) -> "SweepResult":
        """Runs the points ``indices`` (default: all) on ``threads`` threads (default: every
        core) with the GIL released. The rows equal ``wheelrail sweep``'s bit for bit, whatever
        the threads or the grouping of points."""
        return SweepResult(self._inner.run(indices, _progress(progress, "sweep"), threads))


class SweepResult:
    """The rows of some or all points of a sweep."""

    __slots__ = ("_inner",)

    def __init__(self, inner: "_wheelrail.SweepResult"):
        self._inner = inner

    @classmethod
    def concat(cls, parts) -> "SweepResult":
        """Parts of one sweep as one result, ordered by point index (a part of another sweep,
        or a point twice, is an error)."""
        return cls(_wheelrail.SweepResult.concat([p._inner for p in parts]))

    def __len__(self) -> int:
        return len(self._inner)

    @property
    def rows(self) -> list:
        """The rows as dicts of the ``sweep.csv`` columns (None for an empty field)."""
        return self._inner.rows

    @property
    def indices(self) -> list:
        return self._inner.indices

    @property
    def complete(self) -> bool:
        """Whether every point of the sweep is present once."""
        return self._inner.complete

    @property
    def fingerprint(self) -> str:
        return self._inner.fingerprint

    def to_csv(self, path: Union[None, str, "os.PathLike[str]"] = None) -> str:
        """The text ``wheelrail sweep`` writes (``sweep.csv``), also written to ``path``."""
        text = self._inner.to_csv()
        if path is not None:
            with open(os.fspath(path), "w", encoding="utf-8", newline="") as f:
                f.write(text)
        return text

    def to_pandas(self):
        """The rows as a pandas DataFrame: exactly ``pandas.read_csv`` of :meth:`to_csv`
        (``comment="#"``, numbers read exactly), so it equals the reading of the command line's
        ``sweep.csv``; an empty field (None) is NaN."""
        return _read_csv(self.to_csv())

    def __reduce__(self):
        return (SweepResult, (self._inner,))

    def __repr__(self) -> str:
        return repr(self._inner)


def eq3(wheel, track, contact, preload_n: float, roughness: Bands) -> Dict[str, Bands]:
    """Paper eq. 3: the band spectra of the contact force, the wheel and the rail
    displacement for a roughness band spectrum (``Bands`` of reference ``displacement``, e.g.
    ``Bands(**Roughness.paper("moderate", v).to_frequency_bands(v))``), the contact law
    linearised at ``preload_n``. ``wheel``, ``track``, ``contact`` are the scenario forms
    (dicts or JSON), e.g. ``{"rigid": {"mass_kg": 600}}``, ``"standard_fit"``,
    ``{"hertz": {"hertz_constant_n_per_m1_5": 9.41e10}}``."""
    out = _wheelrail.eq3(wheel, track, contact, preload_n, roughness)
    return {k: _bands(v) for k, v in out.items()}


def equivalent_roughness(force: Bands, wheel, track, contact, preload_n: float) -> Bands:
    """The hybrid method's equivalent roughness (reference ``displacement``, on frequency
    bands) of a contact-force band spectrum through the linear model of the same wheel, track
    and contact: ``R = F·S``."""
    return _bands(_wheelrail.equivalent_roughness(force, wheel, track, contact, preload_n))


def rolling_noise(
    roughness: Roughness,
    speed_m_per_s: float,
    contact,
    preload_n: float,
    sound=None,
    low_hz: float = 50.0,
    high_hz: float = 5000.0,
) -> Dict[str, Any]:
    """Rolling-noise sound power of a roughness at a speed through the crate's detailed models
    (``sound``: a scenario's ``outputs.sound``, with its contact ``filter``). Returns ``rail``,
    ``wheel``, ``sleeper``, ``total`` as :class:`Bands` (dB re 1 pW), ``lwa_db`` and
    ``contact_filter`` (its description, None without one)."""
    out = _wheelrail.rolling_noise(roughness, speed_m_per_s, contact, preload_n, sound, low_hz, high_hz)
    for k in ("rail", "wheel", "sleeper", "total"):
        out[k] = _bands(out[k])
    return out


def analyse_profile(distance_m, displacement_m, segment_length_m=None, spike_curvature_per_m=1e3):
    """The wavelength spectrum of a measured record and its ISO 3095 comparison, as
    ``wheelrail roughness`` computes them (``spectrum`` is a :class:`Roughness`; ``iso3095``
    names the bands assessed and those not resolved by the segments)."""
    return _wheelrail.analyse_profile(distance_m, displacement_m, segment_length_m, spike_curvature_per_m)


def roughness_bands(roughness: Roughness, speed_m_per_s: float, low_hz: float = 50.0, high_hz: float = 5000.0) -> Bands:
    """A roughness spectrum on one-third-octave frequency bands at a speed (``f = V/λ``)."""
    return _bands(roughness.to_frequency_bands(speed_m_per_s, low_hz, high_hz))


__all__.append("roughness_bands")
