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
  * graded segments: the pair extrapolation of graded levels 2–3 (edge sizes a/32, a/64: one
    level finer than the default's pair), plus the error the rest of the mesh leaves: graded
    level 1 re-meshed with the rest of the solid at uniform level 4 and the growth 0.15
    (`--fea-graded-rest 4 --fea-growth 0.15`) differs from the default's level 1 by `d`; taking
    that error to fall as `g²` (quadratic elements graded in proportion to the distance), the
    rest of the way to zero is `d/3` more: reference = k∞(2–3) + 4d/3, ± |d|/3;
  * uniform segments (no thin prism): uniform levels 2, 3 and 4, `k = k∞ + C hᵖ` with
    `h = N^(-1/3)` through the three (src/fea/extrapolate.rs); the level-4 value when the three
    do not determine one (not monotone, or an order outside 0.4–4).
`--path LABEL=FLAGS` times one more path beside them, e.g. `--path "one level at a
time=--fea-one-level-at-a-time"` (session 6 ran its binary from before the levels-in-parallel
default with `--path "now, levels in parallel=--fea-parallel-levels"`, that binary's flag).
`--cache FILE` keeps every run (JSON lines) so that several processes can share the work and
`--cached-only` prints the table from what they kept.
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
REST = ["--fea-graded-rest=4", "--fea-growth=0.15", "--fea-max-level=1"]
FINE = ["--fea-min-level=3", "--fea-max-level=3"]
UNIFORM_LEVELS = (2, 3, 4)

CACHE = {}
RUNS = []
STORE = None  # --cache FILE: runs kept across invocations, one JSON line each
CACHED_ONLY = False  # --cached-only: a run not in the cache is missing, not made


class Missing(Exception):
    """A run --cached-only does not have."""


def run(softbot, spec, flags):
    """{segment: row} of one `softbot verify`; each row has wall, load, levels and the fea entry."""
    key = (os.path.basename(spec), tuple(flags))
    if key not in CACHE and CACHED_ONLY:
        raise Missing(key)
    if key not in CACHE:
        CACHE[key] = run_once(softbot, spec, flags)
        if STORE:
            with open(STORE, "a") as f:
                f.write(json.dumps({"spec": key[0], "flags": flags, "rows": CACHE[key]}) + "\n")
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
    l3 = run(softbot, spec, FINE + extra)[seg]["fea"]["levels"][-1]
    rest = run(softbot, spec, REST + extra)[seg]["fea"]["levels"][-1]
    l1, l2 = base["levels"][-2], base["levels"][-1]
    k23 = pair(l2["edge_size"], l3["edge_size"], level_value(l2, q), level_value(l3, q))
    d = level_value(rest, q) - level_value(l1, q)
    ref = k23 + 4 * d / 3
    how = (f"graded 1-2 {base[q]:.6g}, 2-3 {k23:.6g}; graded level 1 {level_value(l1, q):.6g}, with the rest at "
           f"level 4 and growth 0.15 {level_value(rest, q):.6g} ({rest['nodes']} nodes, {100 * d / level_value(l1, q):+.2f} %), x 4/3")
    return ref, abs(d) / 3, how


def uniform_reference(softbot, spec, seg):
    lv = [run(softbot, spec, ["--fea-no-grading", f"--fea-min-level={L}", f"--fea-max-level={L}"])[seg]["fea"]
          ["levels"][-1] for L in UNIFORM_LEVELS]
    h = [x["nodes"] ** (-1 / 3) for x in lv]
    k = [x["k_axial"] for x in lv]
    ks = ", ".join(f"{x:.6g}" for x in k)
    e = three_point(h, k)
    if e is None:
        return k[-1], abs(k[-1] - k[-2]), f"uniform levels 2-4: {ks} (no extrapolation; level 4)"
    return e[0], abs(k[-1] - e[0]), f"uniform levels 2-4: {ks}; k = k_inf + C h^p, p = {e[1]:.2f}"


def graded_of(fea):
    return fea["levels"][-1].get("edge_size") is not None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--softbot", default=os.path.join(ROOT, "target/release/softbot"))
    ap.add_argument("--old-max-level", type=int, default=4)
    ap.add_argument("--bending", action="append", default=[], help="a spec name whose bending references to measure")
    ap.add_argument("--json", help="write every run's fea entries here")
    ap.add_argument("--path", action="append", default=[], metavar="LABEL=FLAGS",
                    help="one more path to time beside the two (flags space-separated)")
    ap.add_argument("--cache", help="keep every run in this file (JSON lines) and reuse the runs it holds")
    ap.add_argument("--cached-only", action="store_true", help="run nothing: print what the cache holds")
    ap.add_argument("--bending-only", action="store_true",
                    help="measure only the bending references (another process measures the rest)")
    ap.add_argument("specs", nargs="*")
    a = ap.parse_args()
    global STORE, CACHED_ONLY
    STORE, CACHED_ONLY = a.cache, a.cached_only
    if STORE and os.path.exists(STORE):
        with open(STORE) as f:
            for line in f:
                r = json.loads(line)
                CACHE[(r["spec"], tuple(r["flags"]))] = r["rows"]
    order = ["flexible_hitch", "caterpillar", "simple_pyramidal", "detailed_pyramidal", "caterpillar_mixed"]
    specs = a.specs or [os.path.join(ROOT, "specs", f"{n}.softbot") for n in order]
    name = lambda spec: os.path.basename(spec).removesuffix(".softbot")
    paths = [("before: uniform", ["--fea-no-grading", f"--fea-max-level={a.old_max_level}"]), ("now: graded", [])]
    paths += [(p.split("=", 1)[0], p.split("=", 1)[1].split()) for p in a.path]
    if not CACHED_ONLY:
        print("load:", subprocess.run(["uptime"], stdout=subprocess.PIPE, text=True).stdout.strip(), flush=True)
    # Every path of every spec first, then the axial references, then the bending ones: what
    # is measured first is what the table needs most.
    for spec in specs:
        for _, flags in paths:
            try:
                run(a.softbot, spec, flags)
            except Missing:
                pass
    refs = {}
    for spec in [] if a.bending_only else specs:
        now = CACHE.get((os.path.basename(spec), ()), {})
        # A bending spec's reference runs solve the bending steps too (the same meshes, the same
        # axial step): k_axial comes from them.
        extra = ["--fea-bending"] if name(spec) in a.bending else []
        for seg, row in now.items():
            try:
                if graded_of(row["fea"]):
                    base = run(a.softbot, spec, extra)[seg]["fea"] if extra else row["fea"]
                    refs[(name(spec), seg)] = graded_reference(a.softbot, spec, seg, base, extra, "k_axial")
                else:
                    refs[(name(spec), seg)] = uniform_reference(a.softbot, spec, seg)
            except Missing:
                pass
    notes = []
    for spec in specs:
        if name(spec) not in a.bending:
            continue
        try:
            base = run(a.softbot, spec, ["--fea-bending"])
            for seg, row in base.items():
                fea = row["fea"]
                if not graded_of(fea):
                    continue
                cf = fea["closed_form"]
                for q in ("k_bend_y", "k_bend_z"):
                    ref, pm, how = graded_reference(a.softbot, spec, seg, fea, ["--fea-bending"], q)
                    series, junction = cf[q], cf[f"{q} series+junction"]
                    pct = lambda v: f"{100 * (v / ref - 1):+.2f} %"
                    notes.append(
                        f"{name(spec)} {seg} {q}: {how} -> {ref:.5e} ± {pm:.1e} N m/rad; today's path {fea[q]:.5e} "
                        f"({pct(fea[q])}, {row['wall']:.1f} s at load {row['load']:.1f}); series {series:.5e} "
                        f"({pct(series)}), series+junction {junction:.5e} ({pct(junction)})")
        except Missing:
            notes.append(f"{name(spec)} bending: not measured (runs missing)")
    print(f"before: `--fea-no-grading --fea-max-level={a.old_max_level}`; now: default settings; "
          + "".join(f"{label}: `{' '.join(flags)}`; " for label, flags in paths[2:]) + "one run at a time.")
    print()
    print("| spec | segment | path | wall s | load | levels | nodes | all nodes | k_FEA (N/m) | vs converged |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for spec in specs:
        results = [(label, CACHE.get((os.path.basename(spec), tuple(flags)))) for label, flags in paths]
        segs = next((rows for _, rows in results if rows), {})
        for seg in segs:
            ref = refs.get((name(spec), seg))
            for label, rows in results:
                if not rows:
                    print(f"| {name(spec)} | {seg} | {label} | not measured | | | | | | |")
                    continue
                r = rows[seg]
                f = r["fea"]
                levels = [lv["level"] for lv in f["levels"]]
                nodes = [lv["nodes"] for lv in f["levels"]]
                lv = f"{levels[0]}-{levels[-1]}" if len(levels) > 1 else str(levels[0])
                vs = f"{100 * (f['k_axial'] / ref[0] - 1):+.2f} %" if ref else "no reference"
                print(f"| {name(spec)} | {seg} | {label} | {r['wall']:.1f} | {r['load']:.1f} | {lv} | {nodes[-1]} |"
                      f" {sum(nodes)} | {f['k_axial']:.3f} | {vs} |")
            if ref:
                print(f"| {name(spec)} | {seg} | converged reference | | | | | | {ref[0]:.3f} ± {ref[1]:.3f} | |")
                notes.insert(0, f"{name(spec)} {seg} k_axial: {ref[2]} -> {ref[0]:.6g} ± {ref[1]:.2g} N/m")
            else:
                notes.insert(0, f"{name(spec)} {seg} k_axial: reference not measured (runs missing)")
    print()
    for n in notes:
        print(f"- {n}")
    if not CACHED_ONLY:
        print()
        print("load:", subprocess.run(["uptime"], stdout=subprocess.PIPE, text=True).stdout.strip())
    if a.json:
        with open(a.json, "w") as f:
            json.dump(RUNS, f, indent=1)


if __name__ == "__main__":
    main()
