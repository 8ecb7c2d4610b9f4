"""The Python package against the compiler: compile's dict equals report.json, batch results
equal compile's reports, bad jobs give error results, errors raise SpecError with file, line
and column, and batch releases the GIL."""

import json
import os
import pathlib
import threading

import pytest

import softbot

ROOT = pathlib.Path(__file__).resolve().parents[2]
HITCH = str(ROOT / "specs" / "flexible_hitch.softbot")
CATERPILLAR = str(ROOT / "specs" / "caterpillar.softbot")
BATCH_KEYS = ["name", "met", "feasible", "mean_rel_error", "targets", "variables", "quantities", "notes"]


def batch_view(segment):
    """What a batch line carries of a report.json segment."""
    view = {k: segment[k] for k in BATCH_KEYS}
    view["limiting"] = [c for c in segment["constraints"] if c["active"]]
    return view


def test_check_returns_the_resolved_model_in_si():
    model = softbot.check(HITCH)
    assert [s["name"] for s in model["segments"]] == ["hitch_segment"]
    stiff = softbot.check(HITCH, params={"E": "0.4MPa"})
    assert stiff["segments"][0]["material"]["youngs_modulus"] == pytest.approx(0.4e6)
    assert model["segments"][0]["material"]["youngs_modulus"] == pytest.approx(0.26e6)


def test_errors_raise_spec_error_with_file_line_and_column():
    with pytest.raises(softbot.SpecError) as e:
        softbot.check(ROOT / "tests" / "cases" / "check" / "typo_in_name.softbot")
    assert "typo_in_name.softbot:20:14" in str(e.value)
    assert "did you mean `body.h`?" in str(e.value)
    with pytest.raises(softbot.SpecError) as e:
        softbot.compile(HITCH, params={"E": "0.4"})
    assert "-D E=0.4:1:3" in str(e.value) and "add a unit" in str(e.value)
    with pytest.raises(softbot.SpecError) as e:
        softbot.compile(HITCH, targets={"mas": "19g"})
    assert "unknown quantity `mas`" in str(e.value) and "did you mean `mass`?" in str(e.value)
    with pytest.raises(FileNotFoundError):
        softbot.compile(ROOT / "specs" / "no_such.softbot")
    assert issubclass(softbot.SpecError, ValueError)
    assert issubclass(softbot.BuildError, softbot.SpecError)


def test_compile_returns_report_json(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    report = softbot.compile(HITCH, params={"E": "0.4MPa"}, targets={"mass": "19.5g"}, seed=2, starts=8)
    assert os.listdir(tmp_path) == [], "no files without out"
    seg = report["segments"][0]
    assert seg["met"] and seg["targets"]["mass"]["target"] == pytest.approx(0.0195)
    assert seg["targets"]["mass"]["rel_error"] < 1e-9
    out = tmp_path / "out"
    written = softbot.compile(HITCH, params={"E": "0.4MPa"}, targets={"mass": "19.5g"}, seed=2, starts=8, out=out)
    assert written == report
    assert json.loads((out / "report.json").read_text()) == report
    assert {"hitch_segment.stl", "hitch_segment.glb", "hitch_segment.scad", "hitch_segment.py"} <= set(os.listdir(out))


def test_batch_results_equal_compile_reports():
    jobs = [
        {"id": "base"},
        {"id": "stiff", "params": {"E": "0.4MPa"}, "targets": {"k_axial": "140N/m"}},
        {"id": "light", "targets": {"mass": "19.5g", "hitch_segment.Ixx": "2.9e-6kg*m^2"}, "seed": 1, "starts": 6},
        {"id": "far", "targets": {"mass": "60g"}},
    ]
    results = softbot.batch(HITCH, jobs)
    assert [r["id"] for r in results] == ["base", "stiff", "light", "far"]
    for job, result in zip(jobs, results):
        report = softbot.compile(
            HITCH,
            params=job.get("params"),
            targets=job.get("targets"),
            seed=job.get("seed", 0),
            starts=job.get("starts", 16),
        )
        assert result["segments"] == [batch_view(s) for s in report["segments"]]
        assert result["met"] == all(s["met"] for s in report["segments"])
    assert [r["met"] for r in results] == [True, True, True, False]
    assert results[3]["segments"][0]["limiting"], "an unreachable target names what limits it"
    # A body of segments: the same numbers through batch and compile.
    body = softbot.batch(CATERPILLAR, [{"id": 0, "params": {"E": "0.3MPa"}}])[0]
    report = softbot.compile(CATERPILLAR, params={"E": "0.3MPa"})
    assert body["segments"] == [batch_view(s) for s in report["segments"]]


def test_bad_jobs_give_error_results_and_the_batch_goes_on():
    results = softbot.batch(
        HITCH,
        [
            {"id": "ok"},
            {"id": "typo", "tragets": {}},
            {"id": "unit", "targets": {"mass": "19 mm"}},
            {"id": "name", "params": {"Q": "1mm"}},
            {"id": "after", "targets": {"mass": "19.5g"}},
        ],
    )
    assert [r["id"] for r in results] == ["ok", "typo", "unit", "name", "after"]
    assert results[0]["met"] and results[4]["met"]
    assert "unknown key `tragets`" in results[1]["error"] and "[jobs line 2:1:" in results[1]["error"]
    assert "`mass` is a mass, but this value is a length" in results[2]["error"]
    assert "the spec has no parameter `Q`" in results[3]["error"]
    assert [r.get("line") for r in results] == [None, 2, 3, 4, None]
    with pytest.raises(softbot.SpecError):
        softbot.batch(ROOT / "tests" / "cases" / "check" / "typo_in_name.softbot", [{}])


def test_batch_threads_do_not_change_results_and_timings_are_optional():
    jobs = [{"id": i, "targets": {"mass": f"{19 + 0.5 * i}g"}} for i in range(6)]
    one = softbot.batch(HITCH, jobs, threads=1)
    two = softbot.batch(HITCH, jobs, threads=2)
    assert one == two
    assert all("seconds" not in r for r in one)
    timed = softbot.batch(HITCH, jobs[:1], timings=True)
    assert timed[0]["seconds"] > 0


def test_batch_releases_the_gil():
    jobs = [{"id": i, "targets": {"mass": f"{19 + 0.1 * i}g"}} for i in range(24)]
    spins = [0]
    during = []
    results = []

    def work():
        before = spins[0]
        results.extend(softbot.batch(HITCH, jobs, threads=1))
        during.append(spins[0] - before)

    t = threading.Thread(target=work)
    t.start()
    # This thread runs Python while the batch runs in native code; with the GIL held there,
    # it could not, and `during` would be 0.
    while t.is_alive():
        spins[0] += 1
    t.join()
    assert len(results) == 24 and all(r["met"] for r in results)
    assert during and during[0] > 1000, during
