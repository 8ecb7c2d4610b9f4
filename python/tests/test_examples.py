"""The examples run: the DEAP genetic algorithm on a small population, and the Dask sweep on
a LocalCluster with the FEA of its best designs fanned out over the workers (coarse meshes;
gmsh and ccx must be on PATH: a missing tool fails the test)."""

import math
import pathlib
import shutil
import sys

import pytest

import softbot

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))

import dask_sweep  # noqa: E402
import ga_caterpillar as ga  # noqa: E402


def test_ga_finds_a_realizable_roomy_segment():
    best, result, history = ga.evolve(population=10, generations=3, seed=1, starts=4)
    assert all(b <= a for a, b in zip(history, history[1:])), "elitism keeps the best"
    assert history[-1] < ga.INFEASIBLE, f"no feasible individual: {history}"
    assert result["met"], result
    p = ga.lumped(best)
    assert ga.frequency(best) >= ga.F_MIN
    assert history[-1] == pytest.approx(p["mass"] / (8 * p["Rga"] ** 2 * p["Lga"]))
    for g, (lo, hi) in ga.RANGES.items():
        assert lo <= p[g] <= hi
    # The design really realizes the individual's lumped targets.
    j = ga.job(best, "best", 16)
    report = softbot.compile(ga.SPEC, params=j["params"], targets=j["targets"])
    seg = report["segments"][0]
    assert seg["met"]
    assert seg["targets"]["mass"]["achieved"] == pytest.approx(p["mass"], rel=1e-3)
    assert seg["targets"]["com_y"]["achieved"] == pytest.approx(2 * p["Rga"], rel=1e-3)
    assert report["body"][0]["length"] == pytest.approx(4 * 2 * p["Lga"], rel=1e-9)
    text = ga.describe(best)
    assert text.startswith("best individual:") and "prisms (mm)" in text


def test_ga_ranks_unrealizable_individuals_behind_realizable_ones():
    pop = [[0.5, 0.5, 0.5, 0.5], [0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.5, 0.5]]
    results = softbot.batch(ga.SPEC, [ga.job(g, i, 4) for i, g in enumerate(pop)])
    scores = [ga.fitness(g, r) for g, r in zip(pop, results)]
    # The middle of the ranges is realizable and fast enough; the lightest, softest, thinnest
    # and shortest segment is fast enough but not realizable (the foot cavity's 2 mm walls
    # limit it); the softest is below F_MIN.
    assert results[0]["met"] and scores[0] == pytest.approx(ga.envelope_density(pop[0]))
    assert max(scores[0], ga.envelope_density(pop[1])) < ga.INFEASIBLE
    assert ga.frequency(pop[1]) >= ga.F_MIN
    assert not results[1]["met"] and scores[1] > ga.INFEASIBLE
    assert any(c["name"].startswith("wall foot_cavity") for c in results[1]["segments"][0]["limiting"])
    assert ga.frequency(pop[2]) < ga.F_MIN and scores[2] > ga.INFEASIBLE


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_sweep_equals_a_local_batch(client):
    jobs = dask_sweep.sweep_jobs(3, 4)
    results = dask_sweep.sweep(client, dask_sweep.SPEC, jobs, chunk=5, threads=1)
    assert results == softbot.batch(dask_sweep.SPEC, jobs)
    assert [r["id"] for r in results] == [j["id"] for j in jobs]
    assert sum(r["met"] for r in results) >= 6
    assert len(client.scheduler_info()["workers"]) == 2


def test_dask_fans_the_fea_of_the_best_designs_out_over_the_workers(client, tmp_path):
    assert shutil.which("gmsh") and shutil.which("ccx"), "gmsh and ccx must be installed (.ci/run)"
    jobs = dask_sweep.sweep_jobs(3, 3)
    results = dask_sweep.sweep(client, dask_sweep.SPEC, jobs, chunk=3, threads=1)
    designs = dask_sweep.best(jobs, results, 2)
    assert len(designs) == 2
    checked = dask_sweep.fan_out_fea(client, dask_sweep.SPEC, designs, str(tmp_path), level=1, cores=1)
    assert [c["id"] for c in checked] == [d["id"] for d in designs]
    for c in checked:
        (s,) = c["segments"]
        assert s["level"] == 1
        assert math.isfinite(s["k_fea"]) and s["k_fea"] > 0
        # The real part is softer than the springs-in-series closed form (shared/reference/
        # fea-RESULTS.md: 1.3-1.9x at converged meshes; a coarse mesh is stiffer).
        assert 0.3 < s["k_fea_over_closed_form"] < 1.1, s
        assert (pathlib.Path(c["out"]) / "report.json").exists()
        assert (pathlib.Path(c["out"]) / "fea").is_dir()
