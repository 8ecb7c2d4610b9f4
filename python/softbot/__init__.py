"""softbot from Python: check a soft-robot spec, compile it, and solve many jobs at once.

softbot turns a ``.softbot`` spec (McHugh, Saunders & Rife, IMECE 2009) into a body whose
signed rectangular prisms match a lumped model's mass, centre of mass, axial stiffness and
principal inertias. This package calls the same compiler as the ``softbot`` command line, in
process:

- :func:`check` -- the resolved model (SI units) of a spec, or :class:`SpecError`;
- :func:`compile` -- the report, as a dict equal to ``report.json``; files only with ``out``;
- :func:`batch` -- many jobs (params and targets) solved in parallel on every core, with the
  GIL released; one result dict per job, in order.

Values carry units as strings, exactly as ``-D`` and ``--target`` take them:
``params={"E": "0.4MPa"}``, ``targets={"mass": "19.5g", "hitch_segment.Ixx": "2.9e-6kg*m^2"}``.
Results are SI (kg, m, N/m, kg m^2).
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterable, List, Mapping, Optional, Union

from ._softbot import BuildError, FeaError, SpecError, __version__
from . import _softbot

__all__ = ["check", "compile", "batch", "SpecError", "BuildError", "FeaError", "__version__"]

PathLike = Union[str, "os.PathLike[str]"]


def _values(name: str, values: Optional[Mapping[str, Any]]) -> Dict[str, str]:
    if values is None:
        return {}
    if not isinstance(values, Mapping):
        raise TypeError(f"{name} must be a dict of NAME: 'VALUE WITH UNIT', not {type(values).__name__}")
    return {str(k): v if isinstance(v, str) else str(v) for k, v in values.items()}


def check(path: PathLike, params: Optional[Mapping[str, str]] = None) -> Dict[str, Any]:
    """Check the spec at ``path`` and return its resolved model (SI) as a dict.

    ``params`` overrides top-level ``param`` values as ``-D`` does, with units:
    ``{"Lga": "20mm"}``. Raises :class:`SpecError` (its text is the rendered diagnostic, with
    file, line and column) when the spec or a param is invalid, and ``OSError`` when the file
    cannot be read.
    """
    defines = [f"{k}={v}" for k, v in _values("params", params).items()]
    return json.loads(_softbot.check(os.fspath(path), defines))


def compile(
    path: PathLike,
    params: Optional[Mapping[str, str]] = None,
    targets: Optional[Mapping[str, str]] = None,
    out: Optional[PathLike] = None,
    seed: int = 0,
    starts: int = 16,
    fea: Optional[int] = None,
    fea_cores: int = 0,
) -> Dict[str, Any]:
    """Solve every segment of the spec at ``path`` and return the report, equal to the
    ``report.json`` that ``softbot compile`` writes for the same inputs.

    ``params`` as ``-D`` takes them (``{"E": "0.4MPa"}``); ``targets`` as ``--target`` takes
    them (``{"mass": "21g", "hitch_segment.Ixx": "2.9e-6kg*m^2"}``); ``seed`` and ``starts``
    set the multistart. Files (report.json, STL, GLB, OpenSCAD, CadQuery) are written only when
    ``out`` names a folder. Whether every target was met is ``all(s["met"] for s in
    report["segments"])``.

    ``fea=N`` (needs ``out``) verifies each segment's axial stiffness by FEA (gmsh + CalculiX,
    mesh levels 1..N, stopping once k changes by < 1 %) before writing, as ``softbot compile
    --fea --fea-max-level N`` does: each segment's report then has an ``"fea"`` entry with
    ``k_axial`` by FEA beside the closed forms; files in ``out/fea``. ``fea_cores`` caps the
    cores it uses (0: every core). Minutes per segment at the finer levels.

    Raises :class:`SpecError` for an invalid spec, param or target, :class:`BuildError` when
    ``out`` is given and the solved solid cannot be built, :class:`FeaError` when the FEA
    cannot run, ``OSError`` for unreadable or unwritable files.
    """
    if fea is not None and out is None:
        raise ValueError("fea needs out: the FEA writes its meshes and results into out/fea")
    job = {
        "params": _values("params", params),
        "targets": _values("targets", targets),
        "seed": seed,
        "starts": starts,
    }
    text = _softbot.compile(
        os.fspath(path), json.dumps(job), None if out is None else os.fspath(out), fea, fea_cores
    )
    return json.loads(text)


def batch(
    path: PathLike,
    jobs: Iterable[Mapping[str, Any]],
    threads: int = 0,
    timings: bool = False,
) -> List[Dict[str, Any]]:
    """Solve many jobs of the spec at ``path`` in parallel and return one dict per job, in
    order.

    Each job is a dict shaped like a ``softbot batch`` input line: ``{"id": ..., "params":
    {...}, "targets": {...}, "seed": 0, "starts": 16}`` (every key but ``id`` optional). A
    result is ``{"id", "met", "segments": [{"name", "met", "feasible", "mean_rel_error",
    "targets", "variables", "limiting", "quantities", "notes"}]}`` (plus ``"seconds"`` with
    ``timings``), its numbers equal to ``compile``'s report; a bad job gives ``{"id", "line",
    "error"}`` with the rendered diagnostic instead, and the others still run. ``line`` is the
    job's 1-based position.

    The spec is parsed once, analyzed once per distinct ``params`` and lowered once per
    model; the GIL is released and ``threads`` worker threads (0: every core) share the jobs.
    Raises :class:`SpecError` only when the spec itself is invalid.
    """
    lines = [json.dumps(dict(j)) for j in jobs]
    return [json.loads(r) for r in _softbot.batch(os.fspath(path), lines, threads, timings)]
