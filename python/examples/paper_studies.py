"""The paper's roughness study (Figs 4–5) and a wheel-flat speed sweep (Fig. 9), from Python.

A notebook-style script: each ``# %%`` cell runs on its own in Jupyter or VS Code, and the whole
file runs as a script::

    python python/examples/paper_studies.py            # 4 seeds per point, 1 s records
    python python/examples/paper_studies.py --quick    # 1 seed, 0.25 s records, coarse speeds

It writes CSV tables and PNG figures under ``target/wheelrail-examples/python/`` and prints a
short table. Every number comes from the crate (``wheelrail``); Python only arranges the runs,
averages the band differences over seeds and plots.
"""

# %% Set-up
import concurrent.futures as cf
import json
import os
import pathlib
import sys
import time

import numpy as np

import wheelrail as wr

QUICK = "--quick" in sys.argv
ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "target" / "wheelrail-examples" / "python"
OUT.mkdir(parents=True, exist_ok=True)

SPEED = 120 / 3.6  # m/s, the study speed of Figs 4–5
LOADS_N = [10e3, 15e3, 25e3, 35e3, 50e3, 70e3, 100e3]
CASES = ["moderate", "intermediate", "corrugated", "extreme"]
DURATION_S, SETTLE_S, SEEDS = (0.25, 0.1, 1) if QUICK else (1.0, 0.2, 4)

# the paper's contact: wheel radius 0.46 m, rail crown radius 0.30 m, steel on steel
HERTZ = {
    "hertz": {
        "geometry": {
            "wheel_rolling_radius_m": 0.46,
            "wheel_transverse_radius_m": None,
            "rail_transverse_radius_m": 0.3,
            "wheel_youngs_modulus_pa": 2.1e11,
            "wheel_poisson_ratio": 0.3,
            "rail_youngs_modulus_pa": 2.1e11,
            "rail_poisson_ratio": 0.3,
        }
    }
}


def roughness_scenario(case, load_n, seed):
    """One point of the study: the rigid 600 kg wheel on the standard track at 120 km/h, the
    Hertzian contact, the paper's roughness case; the linearised contact run on the same
    roughness is the linear reference (``outputs.linearised_run``)."""
    return wr.Scenario(
        {
            "wheel": {"rigid": {"mass_kg": 600.0}},
            "track": "standard_fit",
            "contact": HERTZ,
            "integrator": {"rk4": {"substeps": None}},
            "excitation": {"paper_roughness": {"case": case, "seed": seed}},
            "settings": {
                "preload_n": load_n,
                "sample_rate_hz": 32768.0,
                "duration_s": DURATION_S,
                "settle_s": SETTLE_S,
            },
            "speed_m_per_s": SPEED,
            "bands": {"low_hz": 50.0, "high_hz": 5000.0},
            "outputs": {"time_history": False, "linear": True, "advice": True},
        }
    )


def study_point(args):
    case, load_n = args
    diffs, losses = [], []
    for seed in range(1, SEEDS + 1):
        run = roughness_scenario(case, load_n, seed).run()
        comparison = run.table("linear_comparison.csv")
        diffs.append(comparison["nonlinearity_db"])
        losses.append(run.summary["contact_loss_fraction"])
    advice = json.loads(run.files()["advice.json"])
    return {
        "case": case,
        "load_n": load_n,
        "centre_hz": comparison["centre_hz"],
        "difference_db": np.nanmean(np.array(diffs), axis=0),
        "loss_percent": 100 * float(np.mean(losses)),
        "ratio": advice["r_rms_m"] / advice["static_deflection_m"],
    }


# %% The roughness study: 4 cases × 7 loads, run on two threads (the GIL is released)
t0 = time.perf_counter()
points = [(c, w) for c in CASES for w in LOADS_N]
with cf.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
    study = list(pool.map(study_point, points))
elapsed = time.perf_counter() - t0

print(f"Roughness study at {SPEED * 3.6:.0f} km/h, {SEEDS} seed(s) × {DURATION_S} s per point ({elapsed:.1f} s)")
print(f"{'case':<13} {'W (kN)':>6} {'r/d0':>7} {'mean|ΔL| (dB)':>14} {'loss (%)':>9}")
with open(OUT / "fig4_fig5.csv", "w") as f:
    f.write("case,load_n,r_rms_over_d0,mean_abs_difference_db,contact_loss_percent\n")
    for p in study:
        mean_abs = float(np.nanmean(np.abs(p["difference_db"])))
        p["mean_abs_db"] = mean_abs
        f.write(f"{p['case']},{p['load_n']!r},{p['ratio']!r},{mean_abs!r},{p['loss_percent']!r}\n")
        print(f"{p['case']:<13} {p['load_n'] / 1e3:>6.0f} {p['ratio']:>7.3f} {mean_abs:>14.2f} {p['loss_percent']:>9.2f}")

# %% Figures 4 and 5
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import wheelrail.plot as wplot  # noqa: E402

fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), layout="constrained", sharey=True)
for ax, case in zip(axes.flat, CASES):
    pts = [p for p in study if p["case"] == case]
    wplot.paper_fig4(pts[0]["centre_hz"], [p["difference_db"] for p in pts], [p["load_n"] for p in pts], ax=ax,
                     title=f"Fig. 4: {case} roughness, {SPEED * 3.6:.0f} km/h")
fig.savefig(OUT / "fig4.png", dpi=120)
fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained")
wplot.paper_fig5([p["ratio"] for p in study], [p["mean_abs_db"] for p in study],
                 [p["loss_percent"] for p in study], [p["case"] for p in study], axes=axes)
fig.savefig(OUT / "fig5.png", dpi=120)

# %% A wheel-flat speed sweep (Fig. 9): peak force against speed, as a Sweep
FLATS = {
    "1 mm new": {"depth_m": 1e-3, "wheel_radius_m": 0.46},
    "2 mm new": {"depth_m": 2e-3, "wheel_radius_m": 0.46},
    "2 mm rounded": {"depth_m": 2e-3, "wheel_radius_m": 0.46, "rounded_length_m": 0.121},
}
speeds_kmh = np.arange(10, 161, 30 if QUICK else 10, dtype=float)
W = 100e3
fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
rows = []
for name, flat in FLATS.items():
    sweep = wr.Sweep(
        {
            "scenario": {
                "wheel": {"mass_spring": {"mass_kg": 600.0, "stiffness_n_per_m": 1e10, "contact_mass_kg": 3.0, "damping_n_s_per_m": 0.0}},
                "track": "standard_fit",
                "contact": HERTZ,
                "integrator": {"rk4": {"substeps": None}},
                "excitation": {"flat": {"flat": flat, "arrival_s": 0.04}},
                "settings": {"preload_n": W, "sample_rate_hz": 100e3 if QUICK else 200e3, "duration_s": 0.1, "settle_s": 0.02},
                "speed_m_per_s": 20.0,
                "bands": {"low_hz": 50.0, "high_hz": 5000.0},
                "outputs": {"time_history": False},
            },
            "speeds_m_per_s": list(speeds_kmh / 3.6),
        }
    )
    df = sweep.run().to_pandas()
    df["flat"] = name
    rows.append(df)
    ax.plot(df["speed_m_per_s"] * 3.6, df["peak_force_n"] / W, marker="o", ms=3, label=name)
ax.set_xlabel("Train speed (km/h)")
ax.set_ylabel("Peak contact force / static load W")
ax.set_title(f"Fig. 9 layout: wheel flats, W = {W / 1e3:.0f} kN, mass–spring wheel")
ax.grid(True, alpha=0.3)
ax.legend()
fig.savefig(OUT / "fig9_flat_sweep.png", dpi=120)

import pandas as pd  # noqa: E402

flat_table = pd.concat(rows, ignore_index=True)
flat_table.to_csv(OUT / "fig9_flat_sweep.csv", index=False)
print()
print("Peak force / W of the flats:")
print(flat_table.pivot(index="speed_m_per_s", columns="flat", values="peak_force_n").div(W).rename(index=lambda v: f"{v * 3.6:.0f} km/h").round(2).to_string())
print()
print(f"written: {', '.join(sorted(p.name for p in OUT.iterdir()))} in {OUT}")
