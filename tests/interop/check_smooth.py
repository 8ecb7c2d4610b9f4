#!/usr/bin/env python3
"""Interop checks of `softbot compile --smooth` (issue 12) with the real tools.

Usage: check_smooth.py OUTDIR

OUTDIR holds one smooth compile's report.json, NAME.stl and NAME.glb. For every segment with
a `smooth` entry: trimesh loads NAME.stl (mm) and NAME.glb (m) as watertight, consistently
wound meshes whose volume and centre of mass are the report's smooth ones (volume = smooth
mass / density, centre of mass = the smooth com); admesh finds nothing to fix in NAME.stl and
measures the same volume. (The Khronos glTF validator runs from run.sh.) Exits 1 if any check
fails.
"""

import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import check  # noqa: E402  (the same checks as the rough outputs')

# admesh sums the volume in single precision from the file's f32 normals (check.py's
# REL_ADMESH): over the 1e5 facets of a smooth mesh that drifts by a few 1e-4 (3.3e-4 on
# tests/smooth/small.softbot), where trimesh, in double, agrees to 1e-8.
REL_ADMESH_SMOOTH = 1e-3


def main():
    out = pathlib.Path(sys.argv[1])
    report_json = json.loads((out / "report.json").read_text())
    smooth = [s for s in report_json["segments"] if s.get("smooth")]
    check.report(bool(smooth), f"{out}: {len(smooth)} smooth segment(s) in report.json")
    for s in smooth:
        name, sm = s["name"], s["smooth"]
        volume = sm["mass"] / s["material"]["density"] * 1e9  # mm^3
        com = np.asarray(sm["com"]) * 1e3  # mm
        stl = out / f"{name}.stl"
        check.check_mesh(f"{name}.stl (smooth)", check.trimesh.load(str(stl), force="mesh"), volume, com, 1.0)
        check.check_mesh(f"{name}.glb (smooth)", check.load_glb(out / f"{name}.glb"), volume, com, 1e3)
        check.admesh(f"{name}.stl (smooth)", stl, volume, REL_ADMESH_SMOOTH)
    sys.exit(1 if check.failures else 0)


if __name__ == "__main__":
    main()
