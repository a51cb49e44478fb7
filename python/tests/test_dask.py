"""Sweeps on Dask equal the serial sweep and the command line's file, bit for bit, with two
workers and when a worker is killed in the middle."""

import json
import os
import signal
import time

import pytest

import wheelrail as wr

distributed = pytest.importorskip("distributed")
import wheelrail.dask as wdask  # noqa: E402
from conftest import run_cli  # noqa: E402


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as c, distributed.Client(c) as client:
        yield client


def slow_sweep(tmp_path, docs):
    spec = json.loads((docs / "sweep.json").read_text())
    spec["scenario"]["settings"]["duration_s"] = 4.0
    spec["scenario"]["outputs"] = {"time_history": False}
    spec["seeds"] = [1, 2, 3, 4]
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps(spec))
    return path


def test_two_workers_equal_serial_and_cli(cluster, cli, docs, tmp_path):
    run_cli(cli, "sweep", docs / "sweep.json", "--out", tmp_path)
    cli_text = (tmp_path / "sweep.csv").read_text()
    sweep = wr.Sweep.from_file(docs / "sweep.json")
    for chunk in (None, 1, 5, 100):
        result = wdask.run_sweep(sweep, cluster, chunk_size=chunk)
        assert result.to_csv() == cli_text
    assert result.to_csv() == sweep.run().to_csv()
    import pandas as pd

    ref = wr._read_csv((tmp_path / "sweep.csv").read_text())
    pd.testing.assert_frame_equal(result.to_pandas(), ref, check_exact=True)


def test_killed_worker_gives_the_same_result(cluster, docs, tmp_path):
    path = slow_sweep(tmp_path, docs)
    sweep = wr.Sweep.from_file(path)
    expected = sweep.run().to_csv()
    futures = wdask.sweep_tasks(sweep, cluster, chunk_size=1)
    # wait until both workers are busy and some tasks are done, then kill one mid-task
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        busy = {w: t for w, t in cluster.processing().items() if t}
        if len(busy) == 2 and any(f.done() for f in futures):
            break
        time.sleep(0.01)
    else:
        pytest.fail("the workers never both ran a task")
    victim = sorted(busy)[0]
    done_before = sum(f.done() for f in futures)
    pid = cluster.run(os.getpid, workers=[victim])[victim]
    os.kill(pid, signal.SIGKILL)
    parts = cluster.gather(futures)
    # the worker was lost mid-sweep (its nanny started a new one at another address)
    assert victim not in cluster.scheduler_info()["workers"]
    assert done_before < len(futures)
    result = wr.SweepResult.concat(parts)
    assert result.complete and result.to_csv() == expected


def test_sweeps_of_other_folders_and_failed_calls(cluster, docs, tmp_path):
    # review findings 3 and 4: results of another folder's sweep, or of an earlier call, were
    # returned; a call that failed left the sweep unusable on the client
    spec = json.loads((docs / "sweep.json").read_text())
    spec["scenario"]["excitation"] = {"roughness_csv": {"path": "r.csv", "seed": 1}}
    spec["seeds"] = []
    for name, level in (("A", 10), ("B", 20)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "r.csv").write_text(
            f"wavelength_m,level_db\n0.1,{level}\n0.05,{level - 5}\n0.02,{level - 10}\n0.01,{level - 15}\n"
        )
    a = wr.Sweep(spec, str(tmp_path / "A"))
    b = wr.Sweep(spec, str(tmp_path / "B"))
    ra, rb = wdask.run_sweep(a, cluster), wdask.run_sweep(b, cluster)
    assert ra.to_csv() == a.run().to_csv() and rb.to_csv() == b.run().to_csv()
    assert ra.rows[0]["peak_force_n"] != rb.rows[0]["peak_force_n"]
    with pytest.raises(wr.WheelrailError, match="base folder"):
        wr.SweepResult.concat([a.run([0]), b.run([1])])
    # the file changes between calls: the new call reads it again
    (tmp_path / "A" / "r.csv").write_text("wavelength_m,level_db\n0.1,0\n0.05,-5\n0.02,-10\n0.01,-15\n")
    assert wdask.run_sweep(a, cluster).to_csv() == a.run().to_csv() != ra.to_csv()
    for bad in (2.5, True, 0):
        with pytest.raises((TypeError, ValueError), match="chunk_size"):
            wdask.run_sweep(a, cluster, chunk_size=bad)
    assert wdask.run_sweep(a, cluster, chunk_size=1).complete
