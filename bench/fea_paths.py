#!/usr/bin/env python3
"""FEA bench: for every bundled spec, today's path and the one before it side by side in one
run, against a converged reference measured in the same run.

    python3 bench/fea_paths.py [--softbot target/release/softbot] [--old-max-level 4]
                               [--bending SPEC ...] [--json FILE] [SPEC ...]

Paths (each one `softbot verify SPEC --timings` of the whole spec, one FEA at a time):
  * before: uniform refinement level by level until k changes by < 1 % (`--fea-no-grading`,
    the path before issue 14's grading), capped at `--old-max-level` (default 4: the uniform
    path stops at levels 2–4 on the bundled specs, and level 5 costs minutes a segment);
  * now: the default (meshes graded towards the re-entrant hitch-to-wall edges, the answer the
    extrapolation of graded levels 1–2 to a zero edge size; a solid without thin prisms is
    refined uniformly, as before).

The converged reference of each segment, measured (docs/physics.md, "The converged stiffness"):
  * graded segments: the pair extrapolation of graded levels 3–4 (edge sizes a/64, a/128), plus
    the error the rest of the mesh leaves: graded levels 1–2 re-meshed with the rest of the
    solid at uniform level 4 and the growth 0.15 (`--fea-graded-rest 4 --fea-growth 0.15`)
    differ from the default's by `d`; taking that error to fall as `g²` (quadratic elements
    graded in proportion to the distance), the rest of the way to zero is `d/3` more:
    reference = k∞(3–4) + 4d/3, ± |d|/3;
  * uniform segments (no thin prism): uniform levels 3, 4 and 5, `k = k∞ + C hᵖ` with
    `h = N^(-1/3)` through the three (src/fea/extrapolate.rs); the level-5 value when the three
    do not determine one (not monotone, or an order outside 0.4–4).
With `--bending SPEC` the spec's reference runs and a run of today's path also solve the bending
steps and the bending references are derived the same way, printed beside both closed forms.

Prints `uptime` first and last and the 1-minute load average at the start of each run: the
machine is shared, so compare paths within one run (ratios), not with other runs.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAMBDA = 0.544483736782464  # src/fea/extrapolate.rs: RE_ENTRANT_LAMBDA
REST = ["--fea-graded-rest=4", "--fea-growth=0.15"]
FINE = ["--fea-min-level=3", "--fea-max-level=4"]
UNIFORM_LEVELS = (3, 4, 5)

CACHE = {}
RUNS = []


def run(softbot, spec, flags):
    """{segment: row} of one `softbot verify`; each row has wall, load, levels and the fea entry."""
    key = (spec, tuple(flags))
    if key not in CACHE:
        CACHE[key] = run_once(softbot, spec, flags)
    return CACHE[key]


def run_once(softbot, spec, flags):
    out = tempfile.mkdtemp(prefix="softbot-fea-bench-")
    cmd = [softbot, "verify", spec, "-o", out, "--timings", *flags]
    load = os.getloadavg()[0]
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    if p.returncode not in (0, 5):
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    rows = {}
    for s in report["segments"]:
        fea = s.get("fea")
        if fea:
            rows[s["name"]] = {"wall": wall, "load": load, "exit": p.returncode, "fea": fea}
    subprocess.run(["rm", "-rf", out])
    RUNS.append({"spec": os.path.basename(spec), "flags": flags, "wall": wall, "load": load, "rows": rows})
    print(f"  [{time.strftime('%H:%M:%S')}] {os.path.basename(spec)} {' '.join(flags) or '(default)'}: "
          f"{wall:.1f} s at load {load:.1f}", file=sys.stderr, flush=True)
    return rows


def pair(s1, s2, k1, k2):
    """The graded pair's extrapolation to a zero edge size (src/fea/extrapolate.rs)."""
    return k2 - (k1 - k2) / ((s1 / s2) ** (2 * LAMBDA) - 1)


def three_point(h, k):
    """k∞ and p through (h_i, k_i), h decreasing, or None (src/fea/extrapolate.rs)."""
    d1, d2 = k[0] - k[1], k[1] - k[2]
    if not (h[0] > h[1] > h[2] > 0) or d1 * d2 <= 0:
        return None
    ratio = lambda p: (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p)
    lo, hi = 0.4, 4.0
    target = d1 / d2
    if not ratio(lo) <= target <= ratio(hi):
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ratio(mid) < target else (lo, mid)
    p = 0.5 * (lo + hi)
    c = d2 / (h[1] ** p - h[2] ** p)
    return k[2] - c * h[2] ** p, p


QUANTITIES = {"k_axial": "k_axial", "k_bend_y": "k_bend_y", "k_bend_z": "k_bend_z"}


def level_value(lv, q):
    return lv["k_axial"] if q == "k_axial" else lv.get(q)


def graded_reference(softbot, spec, seg, base, extra, q):
    """(reference, ± uncertainty, how) of a graded segment for quantity q; `base` the fea entry
    of today's path run with the same `extra` flags."""
    fine = run(softbot, spec, FINE + extra)[seg]["fea"]["levels"]
    rest = run(softbot, spec, REST + extra)[seg]["fea"]
    l2 = base["levels"][-1]
    l3, l4 = fine[-2], fine[-1]
    k23 = pair(l2["edge_size"], l3["edge_size"], level_value(l2, q), level_value(l3, q))
    k34 = pair(l3["edge_size"], l4["edge_size"], level_value(l3, q), level_value(l4, q))
    d = rest[q] - base[q]
    ref = k34 + 4 * d / 3
    how = (f"graded 1-2 {base[q]:.6g}, 2-3 {k23:.6g}, 3-4 {k34:.6g}; rest level 4 + growth 0.15 (1-2) "
           f"{rest[q]:.6g} ({100 * d / base[q]:+.2f} %), x 4/3")
    return ref, abs(d) / 3, how


def uniform_reference(softbot, spec, seg):
    lv = [run(softbot, spec, ["--fea-no-grading", f"--fea-min-level={L}", f"--fea-max-level={L}"])[seg]["fea"]
          ["levels"][-1] for L in UNIFORM_LEVELS]
    h = [x["nodes"] ** (-1 / 3) for x in lv]
    k = [x["k_axial"] for x in lv]
    ks = ", ".join(f"{x:.6g}" for x in k)
    e = three_point(h, k)
    if e is None:
        return k[-1], abs(k[-1] - k[-2]), f"uniform levels 3-5: {ks} (no extrapolation; level 5)"
    return e[0], abs(k[-1] - e[0]), f"uniform levels 3-5: {ks}; k = k_inf + C h^p, p = {e[1]:.2f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--softbot", default=os.path.join(ROOT, "target/release/softbot"))
    ap.add_argument("--old-max-level", type=int, default=4)
    ap.add_argument("--bending", action="append", default=[], help="a spec name whose bending references to measure")
    ap.add_argument("--json", help="write every run's fea entries here")
    ap.add_argument("--path", action="append", default=[], metavar="LABEL=FLAGS",
                    help="one more path to time beside the two (flags space-separated)")
    ap.add_argument("specs", nargs="*")
    a = ap.parse_args()
    order = ["flexible_hitch", "caterpillar", "simple_pyramidal", "detailed_pyramidal", "caterpillar_mixed"]
    specs = a.specs or [os.path.join(ROOT, "specs", f"{n}.softbot") for n in order]
    paths = [("before: uniform", ["--fea-no-grading", f"--fea-max-level={a.old_max_level}"]), ("now: graded", [])]
    paths += [(p.split("=", 1)[0], p.split("=", 1)[1].split()) for p in a.path]
    print("load:", subprocess.run(["uptime"], stdout=subprocess.PIPE, text=True).stdout.strip())
    print(f"before: `--fea-no-grading --fea-max-level={a.old_max_level}`; now: default settings; "
          + "".join(f"{label}: `{' '.join(flags)}`; " for label, flags in paths[2:]) + "one run at a time.")
    print()
    print("| spec | segment | path | wall s | load | levels | nodes | all nodes | k_FEA (N/m) | vs converged |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    notes = []
    for spec in specs:
        name = os.path.basename(spec).removesuffix(".softbot")
        results = [(label, run(a.softbot, spec, flags)) for label, flags in paths]
        # The reference runs of a bending spec solve the bending steps too (the same meshes,
        # the same axial step): one set of runs for all three stiffnesses.
        extra = ["--fea-bending"] if name in a.bending else []
        base = run(a.softbot, spec, extra)
        for seg, now in results[1][1].items():
            fea = now["fea"]
            if fea["levels"][-1].get("edge_size") is not None:
                ref, pm, how = graded_reference(a.softbot, spec, seg, base[seg]["fea"], extra, "k_axial")
            else:
                ref, pm, how = uniform_reference(a.softbot, spec, seg)
            for label, rows in results:
                r = rows[seg]
                f = r["fea"]
                levels = [lv["level"] for lv in f["levels"]]
                nodes = [lv["nodes"] for lv in f["levels"]]
                lv = f"{levels[0]}-{levels[-1]}" if len(levels) > 1 else str(levels[0])
                print(f"| {name} | {seg} | {label} | {r['wall']:.1f} | {r['load']:.1f} | {lv} | {nodes[-1]} |"
                      f" {sum(nodes)} | {f['k_axial']:.3f} | {100 * (f['k_axial'] / ref - 1):+.2f} % |")
            print(f"| {name} | {seg} | converged reference | | | | | | {ref:.3f} ± {pm:.3f} | |")
            notes.append(f"{name} {seg} k_axial: {how} -> {ref:.6g} ± {pm:.2g} N/m")
            sys.stdout.flush()
        if extra:
            for seg, now in base.items():
                fea = now["fea"]
                if fea["levels"][-1].get("edge_size") is None:
                    continue
                cf = fea["closed_form"]
                for q in ("k_bend_y", "k_bend_z"):
                    ref, pm, how = graded_reference(a.softbot, spec, seg, fea, ["--fea-bending"], q)
                    series, junction = cf[q], cf[f"{q} series+junction"]
                    pct = lambda v: f"{100 * (v / ref - 1):+.2f} %"
                    notes.append(
                        f"{name} {seg} {q}: {how} -> {ref:.5e} ± {pm:.1e} N m/rad; today's path {fea[q]:.5e} "
                        f"({pct(fea[q])}, {now['wall']:.1f} s at load {now['load']:.1f}); series {series:.5e} "
                        f"({pct(series)}), series+junction {junction:.5e} ({pct(junction)})")
    print()
    for n in notes:
        print(f"- {n}")
    print()
    print("load:", subprocess.run(["uptime"], stdout=subprocess.PIPE, text=True).stdout.strip())
    if a.json:
        with open(a.json, "w") as f:
            json.dump(RUNS, f, indent=1)


if __name__ == "__main__":
    main()
