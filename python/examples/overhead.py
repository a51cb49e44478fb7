"""What the Python layer costs, and what Dask gives, measured in one script.

    python python/examples/overhead.py [--quick] [--cli target/release/wheelrail]

1. The overhead of a Python call against the same Rust call: a short scenario run (0.1 s of
   record) and the receptance of a wheel and of a track on 10⁴ frequencies, each timed through
   the package and inside Rust (``wheelrail._wheelrail._rust_seconds``: the same crate call,
   without argument conversion, thread hand-off or numpy arrays), best of N.
2. A sweep's wall time through ``wheelrail sweep`` (the command line), through
   ``Sweep.run`` on 1 and 2 threads, and through ``wheelrail.dask.run_sweep`` on a
   ``LocalCluster`` of 1 and of 2 single-threaded workers (cluster start-up timed apart),
   checking that every result is the command line's ``sweep.csv`` byte for byte.

Writes ``target/wheelrail-examples/python/overhead.csv`` and prints a table.
"""

import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

import wheelrail as wr
from wheelrail import _wheelrail

QUICK = "--quick" in sys.argv
ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "target" / "wheelrail-examples" / "python"
OUT.mkdir(parents=True, exist_ok=True)
CLI = sys.argv[sys.argv.index("--cli") + 1] if "--cli" in sys.argv else str(ROOT / "target" / "release" / "wheelrail")
REPEATS = 5 if QUICK else 20


def best(f, repeats=REPEATS):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


rows = []


def record(what, python_s, rust_s):
    rows.append((what, python_s, rust_s))
    print(f"{what:<44} {python_s * 1e3:>10.3f} ms {rust_s * 1e3:>10.3f} ms {100 * (python_s / rust_s - 1):>9.1f} %")


def main():
    print(f"{'call (best of %d)' % REPEATS:<44} {'Python':>13} {'Rust':>13} {'overhead':>10}")
    spec = json.loads((ROOT / "docs" / "scenario.json").read_text())
    spec["settings"]["duration_s"] = 0.1
    spec["outputs"] = {"time_history": True}
    scenario = wr.Scenario(spec)
    record("scenario run (0.1 s record)", best(lambda: scenario.run()),
           min(_wheelrail._rust_seconds("scenario_run", spec, [], REPEATS)))
    record("scenario run + record() arrays", best(lambda: scenario.run().record()),
           min(_wheelrail._rust_seconds("scenario_run", spec, [], REPEATS)))
    freqs = np.logspace(1, np.log10(5000), 10_000)
    for what, doc in (("wheel_receptance", {"rigid": {"mass_kg": 600.0}}),
                      ("track_receptance", "standard_fit"),
                      ("track_receptance", {"timoshenko": {}})):
        f = wr.wheel_receptance if what == "wheel_receptance" else wr.track_receptance
        label = f"{what} {json.dumps(doc)[:22]} on 10^4 frequencies"
        record(label, best(lambda: f(doc, freqs)), min(_wheelrail._rust_seconds(what, doc, freqs, REPEATS)))

    # sweeps
    sweep_spec = json.loads((ROOT / "docs" / "sweep.json").read_text())
    sweep_spec["scenario"]["settings"]["duration_s"] = 0.5 if QUICK else 10.0
    sweep_spec["scenario"]["outputs"] = {"time_history": False}
    tmp = pathlib.Path(tempfile.mkdtemp())
    (tmp / "sweep.json").write_text(json.dumps(sweep_spec))
    sweep = wr.Sweep.from_file(tmp / "sweep.json")
    print()
    print(f"sweep of {len(sweep)} points, {sweep_spec['scenario']['settings']['duration_s']} s records")
    t = time.perf_counter()
    subprocess.run([CLI, "sweep", str(tmp / "sweep.json"), "--out", str(tmp / "cli")], check=True, capture_output=True)
    cli_s = time.perf_counter() - t
    reference = (tmp / "cli" / "sweep.csv").read_text()
    timings = {"wheelrail sweep (command line, every core)": cli_s}
    for threads in (1, 2):
        t = time.perf_counter()
        text = sweep.run(threads=threads).to_csv()
        timings[f"Sweep.run, {threads} thread(s)"] = time.perf_counter() - t
        assert text == reference, "Sweep.run differs from the command line"

    from distributed import Client, LocalCluster

    import wheelrail.dask as wdask

    for workers in (1, 2):
        t = time.perf_counter()
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
            client.run(lambda: __import__("wheelrail"))  # workers import the package before timing
            started = time.perf_counter() - t
            t = time.perf_counter()
            result = wdask.run_sweep(sweep, client)
            timings[f"Dask, LocalCluster of {workers} worker(s)"] = time.perf_counter() - t
            timings[f"  (cluster start-up, {workers} worker(s))"] = started
        assert result.to_csv() == reference, "the Dask sweep differs from the command line"
    for k, v in timings.items():
        print(f"{k:<44} {v:>10.3f} s")
    print("every sweep result equals the command line's sweep.csv byte for byte")

    with open(OUT / "overhead.csv", "w") as f:
        f.write("what,python_s,rust_s\n")
        for what, p, r in rows:
            f.write(f"{what},{p!r},{r!r}\n")
        for k, v in timings.items():
            f.write(f"{k.strip()},{v!r},\n")
    print(f"written: {OUT / 'overhead.csv'}")


# the Dask workers import this file again: the measurement runs only as the script itself
if __name__ == "__main__":
    main()
