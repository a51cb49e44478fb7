"""Sweeps on Dask: a sweep's points as tasks on any ``distributed.Client``.

Install with ``pip install "wheelrail[dask]"``. Every point carries its own seed (the sweep's
``seeds`` list, or the scenario's), so the rows do not depend on which worker computed them or
in which group: the result equals ``wheelrail sweep`` bit for bit, whatever the number of
workers, and a task lost with its worker is recomputed by Dask to the same rows.

One laptop::

    from distributed import Client, LocalCluster
    import wheelrail as wr, wheelrail.dask
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        result = wheelrail.dask.run_sweep(wr.Sweep.from_file("docs/sweep.json"), client)
    result.to_csv("sweep.csv")          # the bytes `wheelrail sweep` writes
    df = result.to_pandas()

A Slurm or PBS cluster (``pip install dask-jobqueue``)::

    from dask_jobqueue import SLURMCluster       # or PBSCluster
    cluster = SLURMCluster(cores=8, processes=8, memory="16GB", walltime="02:00:00")
    cluster.scale(jobs=10)                      # 10 batch jobs of 8 workers
    client = Client(cluster)
    result = wheelrail.dask.run_sweep(sweep, client)

Kubernetes (``pip install dask-kubernetes``, an image with ``wheelrail`` installed)::

    from dask_kubernetes.operator import KubeCluster
    cluster = KubeCluster(name="wheelrail", image="registry.example/wheelrail:0.2", n_workers=20)
    client = Client(cluster)
    result = wheelrail.dask.run_sweep(sweep, client)

Relative file paths in the sweep's scenario (a roughness CSV, a measured profile) are read by
the workers from the sweep's ``base_dir``: on a cluster it must be a folder every worker sees
(a shared file system), or the scenario must carry its data inline.
"""

from __future__ import annotations

from typing import Any, Callable, List, Optional, Sequence

from . import Sweep, SweepResult

__all__ = ["run_sweep", "sweep_tasks"]


def _run_points(sweep: Sweep, indices: Sequence[int]) -> SweepResult:
    # one thread per task: the workers' own threads are the parallelism
    return sweep.run(list(indices), threads=1)


def _chunks(points: int, chunk_size: int) -> List[List[int]]:
    return [list(range(i, min(i + chunk_size, points))) for i in range(0, points, chunk_size)]


def sweep_tasks(sweep: Sweep, client, chunk_size: int = 1, retries: int = 3):
    """Submits the sweep's points to ``client`` in groups of ``chunk_size`` and returns the
    futures (each resolves to a :class:`wheelrail.SweepResult` of its points). Points of one
    group share the track's fit; groups are independent tasks, new at every call (a result of
    an earlier call is never reused: the files a sweep reads may have changed since)."""
    _check_count("chunk_size", chunk_size, 1)
    _check_count("retries", retries, 0)
    # every call makes tasks of its own (pure=False): the rows depend on the files the sweep
    # reads too, which its JSON does not hold, so a result of an earlier call is never reused
    remote = client.scatter(sweep, broadcast=True, hash=False)
    return [
        client.submit(_run_points, remote, chunk, retries=retries, pure=False)
        for chunk in _chunks(len(sweep), chunk_size)
    ]


def _check_count(name: str, value, least: int) -> None:
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < least:
        e = (TypeError if not isinstance(value, numbers.Integral) or isinstance(value, bool) else ValueError)(
            f"`{name}` = {value!r}: must be an integer of at least {least}"
        )
        e.parameter = name
        raise e


def run_sweep(
    sweep: Sweep,
    client,
    chunk_size: Optional[int] = None,
    retries: int = 3,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> SweepResult:
    """Runs every point of ``sweep`` as Dask tasks on ``client`` and returns the whole result
    (ordered by point, complete): ``result.to_csv()`` is the text ``wheelrail sweep`` writes,
    ``result.to_pandas()`` its DataFrame.

    ``chunk_size``: points per task (default: about four tasks per worker thread, at most 64
    points, at least 1; a sweep with a fitted track fits it once per task). ``retries``: how
    many times Dask retries a task that raised (a task lost with its worker is rescheduled by
    Dask whatever this says). ``progress(done, total)``: called as tasks finish."""
    from distributed import as_completed

    if chunk_size is not None:
        _check_count("chunk_size", chunk_size, 1)
    if chunk_size is None:
        threads = max(1, sum(client.nthreads().values()))
        chunk_size = max(1, min(64, len(sweep) // (4 * threads) or 1))
    futures = sweep_tasks(sweep, client, chunk_size, retries)
    parts = []
    done = 0
    for future in as_completed(futures):
        part = future.result()
        parts.append(part)
        done += len(part)
        if progress is not None:
            progress(done, len(sweep))
    result = SweepResult.concat(parts)
    if not result.complete:
        raise RuntimeError(
            f"the Dask sweep returned {len(result)} of {len(sweep)} points (a bug: please report it)"
        )
    return result
