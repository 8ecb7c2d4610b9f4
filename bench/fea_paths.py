#!/usr/bin/env python3
"""FEA bench: for every bundled spec, today's path (the whole solid, `--fea-no-symmetry`) and
the new one (the mirror-symmetric part only, the default) side by side in one run.

    python3 bench/fea_paths.py [--softbot target/release/softbot] [--max-level N] [SPEC ...]

Prints, per spec and path: wall time (s), the final level and its nodes, k_FEA (N/m), and
the difference from the reference: today's path's k (or --reference SPEC=K, N/m, a converged
value from docs/physics.md). The nodes are those meshed (a quarter of the solid for the new path). Runs one FEA at a time.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PATHS = [("whole solid (before)", ["--fea-no-symmetry"]), ("symmetric part (now)", [])]


def run(softbot, spec, flags, max_level):
    out = tempfile.mkdtemp(prefix="softbot-fea-bench-")
    cmd = [softbot, "verify", spec, "-o", out, f"--fea-max-level={max_level}", "--timings", *flags]
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    if p.returncode not in (0, 3, 5):
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    rows = []
    for s in report["segments"]:
        fea = s.get("fea")
        if fea:
            last = fea["levels"][-1]
            rows.append((s["name"], wall, fea["level"], last["nodes"], fea["k_axial"]))
    subprocess.run(["rm", "-rf", out])
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--softbot", default=os.path.join(ROOT, "target/release/softbot"))
    ap.add_argument("--max-level", type=int, default=5)
    ap.add_argument("--reference", action="append", default=[], help="SPEC=K (N/m)")
    ap.add_argument("specs", nargs="*")
    a = ap.parse_args()
    specs = a.specs or sorted(
        os.path.join(ROOT, "specs", f) for f in os.listdir(os.path.join(ROOT, "specs")) if f.endswith(".softbot")
    )
    refs = dict(r.split("=", 1) for r in a.reference)
    print(f"{'spec':<24} {'segment':<18} {'path':<22} {'wall s':>7} {'level':>5} {'nodes':>8} {'k_FEA N/m':>10} {'vs ref':>8}")
    for spec in specs:
        name = os.path.basename(spec).removesuffix(".softbot")
        results = [(label, run(a.softbot, spec, flags, a.max_level)) for label, flags in PATHS]
        for i in range(len(results[0][1])):
            ref = float(refs[name]) if name in refs else results[0][1][i][4]
            for label, rows in results:
                seg, wall, level, nodes, k = rows[i]
                print(f"{name:<24} {seg:<18} {label:<22} {wall:>7.1f} {level:>5} {nodes:>8} {k:>10.3f} {100 * (k / ref - 1):>+7.2f}%")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
