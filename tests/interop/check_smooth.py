#!/usr/bin/env python3
"""Interop checks of `softbot compile --smooth` (issue 12) with the real tools.

Usage: check_smooth.py OUTDIR

OUTDIR holds one smooth compile's report.json, NAME.stl and NAME.glb. For every segment and
body with a `smooth` entry: trimesh loads NAME.stl (mm) and NAME.glb (m) as watertight, consistently
wound meshes whose volume and centre of mass are the report's smooth ones (volume = smooth
mass / density, centre of mass = the smooth com); admesh finds nothing to fix in NAME.stl and
measures the same volume; with --cad, also NAME.scad (OpenSCAD renders the smooth solid within
REL_SCAD of the mesh's volume) and NAME.py (CadQuery writes NAME.step, which re-imports as one
valid solid with curved faces, cylindrical, toroidal or spline ones counted, whose volume is
within REL_STEP of the mesh's), for every segment and body. (The Khronos glTF validator runs
from run.sh.) Exits 1 if any check fails.
"""

import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import check  # noqa: E402  (the same checks as the rough outputs')

# admesh sums the volume in single precision from the file's f32 normals (check.py's
# REL_ADMESH): over the 1e5 facets of a smooth mesh that drifts by a few 1e-4 (3.3e-4 on
# tests/smooth/small.softbot), where trimesh, in double, agrees to 1e-8.
REL_ADMESH_SMOOTH = 1e-3
REL_SCAD = 1e-3
# The B-rep's fillets are rolling-ball fillets, the mesh's the SDF's circular-fillet union: they
# are the same surface only where two perpendicular faces meet (docs/smoothing.md, "STEP").
REL_STEP = 1e-4


def step(label, py, volume, work):
    """Run NAME.py; its STEP must be one valid solid with curved faces and the mesh's volume."""
    script = work / py.name
    shutil.copy(py, script)
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, cwd=work)
    path = work / (py.stem + ".step")
    if run.returncode != 0 or not path.exists():
        check.report(False, f"{label}: CadQuery script failed ({run.returncode}): {run.stderr[-800:]}")
        return
    unfilleted = [l for l in run.stdout.splitlines() if l.startswith("not filleted")]
    check.report(not unfilleted, f"{label}: every edge where two boxes meet filleted {unfilleted[:3]}")
    import cadquery as cq

    shape = cq.importers.importStep(str(path))
    solids = shape.solids().vals()
    check.report(len(solids) == 1, f"{label}: STEP re-imports as {len(solids)} solid(s)")
    check.report(all(s.isValid() for s in solids), f"{label}: STEP solid is valid (BRepCheck)")
    kinds = {}
    for f in shape.faces().vals():
        kinds[f.geomType()] = kinds.get(f.geomType(), 0) + 1
    curved = sum(n for k, n in kinds.items() if k != "PLANE")
    check.report(curved > 0 and kinds.get("CYLINDER", 0) > 0, f"{label}: STEP faces {dict(sorted(kinds.items()))}")
    v = sum(s.Volume() for s in solids)
    r = check.rel(v, volume)
    check.report(r <= REL_STEP, f"{label}: STEP volume {v:.4f} mm^3 vs the mesh's {volume:.4f} (rel {r:.1e})")


def main():
    cad = "--cad" in sys.argv[1:]
    out = pathlib.Path([a for a in sys.argv[1:] if a != "--cad"][0])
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
    # Every smooth body: its STL and GLB are the report's body smooth solid (the hard union of
    # its segments' smooth solids, measured on its own mesh).
    density = {s["name"]: s["material"]["density"] for s in report_json["segments"]}
    for b in report_json.get("body", []):
        sm = b.get("smooth")
        if not sm:
            continue
        name = b["name"]
        volume = sm["mass"] / density[b["segment"]] * 1e9  # mm^3
        com = np.asarray(sm["com"]) * 1e3  # mm
        stl = out / f"{name}.stl"
        check.check_mesh(f"{name}.stl (smooth body)", check.trimesh.load(str(stl), force="mesh"), volume, com, 1.0)
        check.check_mesh(f"{name}.glb (smooth body)", check.load_glb(out / f"{name}.glb"), volume, com, 1e3)
        check.admesh(f"{name}.stl (smooth body)", stl, volume, REL_ADMESH_SMOOTH)
    if cad:
        # Every segment and body: the smooth mesh (its STL, checked above for the segments) is
        # the truth the scripts must rebuild.
        with tempfile.TemporaryDirectory(prefix="softbot-smooth-") as tmp:
            work = pathlib.Path(tmp)
            for stl in sorted(out.glob("*.stl")):
                name = stl.stem
                volume = abs(check.trimesh.load(str(stl), force="mesh").volume)
                scad = out / f"{name}.scad"
                if scad.exists():
                    check.openscad_volume(f"{name}.scad (smooth)", scad, volume, work, REL_SCAD)
                py = out / f"{name}.py"
                if py.exists():
                    step(f"{name}.py (smooth)", py, volume, work)
    sys.exit(1 if check.failures else 0)


if __name__ == "__main__":
    main()
