"""A distributed sweep on Dask: many softbot jobs spread over a cluster's workers, then FEA
verification (gmsh + CalculiX) of the best designs fanned out over the same workers.

The sweep is a grid over Young's modulus E (a param: the spec is re-analyzed per value) and
the segment mass target (the other five targets are the paper's Table 2). It is cut into
chunks; each worker solves a chunk with one softbot.batch call (the spec parsed once per
chunk, each model lowered once). The results come back in input order. Then the `--verify`
best designs (every target met, smallest mean relative error) are checked by FEA, one design
per worker task: the expensive part (seconds at mesh level 1, minutes at the finer levels).

    python examples/dask_sweep.py                      # a LocalCluster on this machine
    python examples/dask_sweep.py --scheduler tcp://10.0.0.5:8786   # a running cluster
    python examples/dask_sweep.py --slurm 8            # 8 Slurm jobs via dask-jobqueue

On a real cluster every worker needs `pip install .` of this repository (the same softbot)
and, for the FEA, gmsh and ccx on PATH; docs/python.md has the Slurm set-up.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import tempfile
import time
from typing import Dict, List, Optional

import softbot

SPEC = str(pathlib.Path(__file__).resolve().parents[1] / "specs" / "flexible_hitch.softbot")


def sweep_jobs(n_modulus: int, n_mass: int) -> List[dict]:
    """The grid: E from 0.15 to 0.5 MPa, the mass target from 18 to 23 g."""
    jobs = []
    for i in range(n_modulus):
        e = 0.15 + (0.5 - 0.15) * i / max(1, n_modulus - 1)
        for j in range(n_mass):
            m = 18.0 + 5.0 * j / max(1, n_mass - 1)
            jobs.append({"id": f"E{e:.4f}-m{m:.3f}", "params": {"E": f"{e:.4f}MPa"}, "targets": {"mass": f"{m:.3f}g"}})
    return jobs


def run_chunk(spec: str, chunk: List[dict], threads: int) -> List[dict]:
    """One worker task: a chunk of jobs in one batch call."""
    return softbot.batch(spec, chunk, threads=threads)


def sweep(client, spec: str, jobs: List[dict], chunk: int, threads: int) -> List[dict]:
    """Every job's result, in input order, solved over the cluster's workers."""
    chunks = [jobs[i : i + chunk] for i in range(0, len(jobs), chunk)]
    futures = client.map(run_chunk, [spec] * len(chunks), chunks, [threads] * len(chunks), pure=False)
    return [r for part in client.gather(futures) for r in part]


def best(jobs: List[dict], results: List[dict], count: int) -> List[dict]:
    """The `count` jobs whose designs met every target with the smallest mean error."""
    met = [(max(s["mean_rel_error"] for s in r["segments"]), i) for i, r in enumerate(results) if r.get("met")]
    return [jobs[i] for _, i in sorted(met)[:count]]


def verify(spec: str, job: dict, out_root: str, level: int, cores: int) -> Dict[str, object]:
    """One worker task: compile a design and check its stiffness by FEA up to mesh `level`."""
    out = os.path.join(out_root, job["id"])
    started = time.perf_counter()
    report = softbot.compile(spec, params=job.get("params"), targets=job.get("targets"), out=out, fea=level, fea_cores=cores)
    segments = []
    for s in report["segments"]:
        fea = s["fea"]
        segments.append(
            {
                "name": s["name"],
                "k_closed_form": s["quantities"]["k_axial"],
                "k_fea": fea["k_axial"],
                "level": fea["level"],
                "k_fea_over_closed_form": fea["ratio"],
            }
        )
    return {"id": job["id"], "out": out, "seconds": time.perf_counter() - started, "segments": segments}


def fan_out_fea(client, spec: str, designs: List[dict], out_root: str, level: int, cores: int) -> List[dict]:
    """FEA of each design as its own worker task, results in the designs' order."""
    n = len(designs)
    futures = client.map(verify, [spec] * n, designs, [out_root] * n, [level] * n, [cores] * n, pure=False)
    return client.gather(futures)


def make_client(scheduler: Optional[str], slurm: int, workers: int):
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    if slurm:
        from dask_jobqueue import SLURMCluster  # pip install dask-jobqueue

        cluster = SLURMCluster(cores=1, processes=1, memory="4GB", walltime="01:00:00")
        cluster.scale(jobs=slurm)
        return Client(cluster), cluster
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    return Client(cluster), cluster


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scheduler", help="address of a running Dask scheduler")
    ap.add_argument("--slurm", type=int, default=0, metavar="JOBS", help="start JOBS Slurm workers (dask-jobqueue)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="LocalCluster workers")
    ap.add_argument("--modulus", type=int, default=8, help="grid points in E")
    ap.add_argument("--mass", type=int, default=25, help="grid points in the mass target")
    ap.add_argument("--chunk", type=int, default=50, help="jobs per worker task")
    ap.add_argument("--verify", type=int, default=2, help="best designs to check by FEA")
    ap.add_argument("--fea-level", type=int, default=1, help="finest FEA mesh level (1: coarse, 5: converged)")
    ap.add_argument("--out", default=None, help="folder for the verified designs (default: a temporary one)")
    args = ap.parse_args()

    client, cluster = make_client(args.scheduler, args.slurm, args.workers)
    try:
        jobs = sweep_jobs(args.modulus, args.mass)
        started = time.perf_counter()
        results = sweep(client, SPEC, jobs, args.chunk, threads=1)
        seconds = time.perf_counter() - started
        met = sum(1 for r in results if r.get("met"))
        workers = len(client.scheduler_info()["workers"])
        print(f"sweep: {len(jobs)} jobs on {workers} workers in {seconds:.2f} s ({len(jobs) / seconds:.0f} jobs/s); {met} met every target")
        designs = best(jobs, results, args.verify)
        out_root = args.out or tempfile.mkdtemp(prefix="softbot-sweep-")
        started = time.perf_counter()
        checked = fan_out_fea(client, SPEC, designs, out_root, args.fea_level, cores=1)
        print(f"FEA (level <= {args.fea_level}) of {len(checked)} designs in {time.perf_counter() - started:.1f} s:")
        for c in checked:
            for s in c["segments"]:
                print(
                    f"  {c['id']} {s['name']}: k closed form {s['k_closed_form']:.1f} N/m, k FEA {s['k_fea']:.1f} N/m "
                    f"(level {s['level']}, ratio {s['k_fea_over_closed_form']:.3f}), {c['seconds']:.1f} s, files in {c['out']}"
                )
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    main()
