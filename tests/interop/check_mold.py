"""Interop checks of the molds `softbot mold` wrote (issue 5), with trimesh, manifold3d and OpenSCAD.

Usage: check_mold.py OUTDIR

For every mold in OUTDIR/report.json:
  * every part's STL is a closed, consistently wound solid with the volume the report gives;
  * every part's .scad renders in OpenSCAD to the same solid (volume and bounding box);
  * the assembled mold (NAME.mold.glb: every part in the part's frame, so shared faces are the
    same f32 numbers) has no two parts sharing volume (pairwise intersections by manifold3d);
  * the cavity, the block less every part, has the volume of the silicone to mix (the cast part
    plus sprues and vents) and is one connected region that reaches the top of the block (the
    sprues' mouths);
  * the clamping bolts' holes each run clear through both halves, from the block's top to its
    bottom, as report.json places them;
  * each half keeps the printed-wall minimum (issue 13), measured independently of softbot's
    check: rays cast along the three axes through the half (trimesh) find no run of material
    thinner than the wall report.json gives as the half's thinnest (nor than `printed_wall`),
    and a ray through that reported wall measures its thickness;
  * every core is located in its seat with the stated `core_clearance` (issue 13): moved by
    less than it across its pull it meets no other part, moved past its reported travel it
    meets one (manifold3d).
Prints an ok/FAIL line per check; exits 1 if any failed.
"""

import json
import os
import subprocess
import sys
import tempfile

import manifold3d
import numpy as np
import trimesh

failed = 0


def report(ok, what):
    global failed
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failed += 1


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def merged(mesh):
    mesh = mesh.copy()
    mesh.merge_vertices(merge_tex=True, merge_norm=True)
    return mesh


def solid(mesh):
    """A manifold3d solid of a trimesh mesh, in mm."""
    m = manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.asarray(mesh.vertices, dtype=np.float32),
            tri_verts=np.asarray(mesh.faces, dtype=np.uint32),
        )
    )
    return m


def check_part(label, stl, scad, volume_mm3, work):
    mesh = trimesh.load(stl, force="mesh")
    report(mesh.is_watertight and mesh.is_winding_consistent, f"{label}: STL is closed and consistently wound")
    report(rel(mesh.volume, volume_mm3) < 1e-5, f"{label}: STL volume {mesh.volume:.4f} mm^3 = report {volume_mm3:.4f}")
    out = os.path.join(work, os.path.basename(scad) + ".stl")
    r = subprocess.run(["openscad", "-o", out, scad], capture_output=True, text=True, timeout=900)
    if r.returncode != 0 or not os.path.exists(out):
        report(False, f"{label}: openscad failed: {r.stderr.strip()[-400:]}")
        return
    rendered = trimesh.load(out, force="mesh")
    same_bounds = np.abs(rendered.bounds - mesh.bounds).max() < 2e-3
    report(
        rendered.is_watertight and rel(rendered.volume, mesh.volume) < 1e-5 and same_bounds,
        f"{label}: .scad renders to the same part (volume {rendered.volume:.4f} vs {mesh.volume:.4f} mm^3, "
        f"bounds within {np.abs(rendered.bounds - mesh.bounds).max():.2e} mm)",
    )


def check_assembly(label, glb, mold, design):
    scene = trimesh.load(glb, force="scene")
    parts = {}
    for node in scene.graph.nodes_geometry:
        transform, geometry = scene.graph[node]
        mesh = merged(scene.geometry[geometry]).apply_transform(transform)
        mesh.apply_scale(1e3)  # m -> mm
        parts[node] = mesh
    names = [p["name"] for p in mold["parts"]]
    report(sorted(parts) == sorted(names), f"{label}: the assembly holds the {len(names)} parts")
    check_walls(label, parts, mold)
    solids = {n: solid(parts[n]) for n in names if n in parts}
    for n, s in solids.items():
        report(s.status() == manifold3d.Error.NoError and s.volume() > 0, f"{label}: {n} is a manifold solid")
    worst = 0.0
    pairs = 0
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if a in solids and b in solids:
                v = (solids[a] ^ solids[b]).volume()
                worst = max(worst, v)
                pairs += 1
    report(worst <= 1e-9, f"{label}: no two of the {len(names)} parts intersect ({pairs} pairs, largest {worst:.3e} mm^3)")
    union = manifold3d.Manifold.batch_boolean(list(solids.values()), manifold3d.OpType.Add)
    # The block is the halves' bounding box (the anchors' pins stand out of it by their grips).
    halves = [solids[p["name"]] for p in mold["parts"] if p["role"] in ("lower", "upper") and p["name"] in solids]
    box = manifold3d.Manifold.batch_boolean(halves, manifold3d.OpType.Add).bounding_box()
    lo, hi = box[:3], box[3:]
    block = manifold3d.Manifold.cube([hi[k] - lo[k] for k in range(3)]).translate(lo)
    cavity = block - union
    check_anchor_pins(label, mold, solids, cavity, design)
    check_cores(label, mold, solids)
    silicone = mold["silicone"]["total_volume"] * 1e9
    # The space the parts leave: the cavity, open at the sprues' mouths on the block's top, and
    # the small closed gaps around the registration keys (inside the keys' pockets).
    pieces = cavity.decompose()
    top = hi[1]
    open_top = [p for p in pieces if abs(p.bounding_box()[4] - top) < 1e-6]
    pockets = [(np.array(k["at"]) * 1e3, np.array(k["size"]) * 1e3) for k in mold["key_pockets"]]

    def in_a_pocket(p):
        b = np.array(p.bounding_box())
        return any(
            np.all(b[:3] >= at - size / 2 - 1e-4) and np.all(b[3:] <= at + size / 2 + 0.75 * mold["key"] * 1e3 + 1e-4)
            for at, size in pockets
        )

    bolts = [(np.array(b["at"]) * 1e3, np.array(b["size"]) * 1e3) for b in mold["bolt_holes"]]

    def a_bolt_hole(p):
        b = np.array(p.bounding_box())
        return any(np.abs(b[:3] - (at - size / 2)).max() < 1e-3 and np.abs(b[3:] - (at + size / 2)).max() < 1e-3
                   for at, size in bolts)

    through = [p for p in open_top if a_bolt_hole(p)]
    report(
        len(bolts) >= 2 and len(through) == len(bolts) and all(abs(p.bounding_box()[1] - lo[1]) < 1e-6 for p in through),
        f"{label}: the {len(bolts)} clamping bolt holes each run clear through both halves ({len(through)} found)",
    )
    open_top = [p for p in open_top if not a_bolt_hole(p)]
    gaps = [p for p in pieces if p not in open_top and p not in through]
    # A bonded piece's copies may be islands that nothing in the mold joins (the top piece of a
    # body): each must then open at a sprue of its own. A one-block mold's cavity is one region.
    regions = len(mold["sprues"]) if mold.get("bond") else 1
    sprues = [np.array(s["at"]) * 1e3 for s in mold["sprues"]]

    def fed(p):
        b = np.array(p.bounding_box())
        return any(b[0] <= s[0] <= b[3] and b[2] <= s[2] <= b[5] for s in sprues)

    report(
        1 <= len(open_top) <= regions and all(fed(p) for p in open_top) and all(in_a_pocket(p) for p in gaps),
        f"{label}: the cavity is {len(open_top)} region(s), each open at a sprue ({len(sprues)}), "
        f"the {len(gaps)} other gaps are the keys' clearances",
    )
    if open_top:
        v = sum(p.volume() for p in open_top)
        report(rel(v, silicone) < 1e-6, f"{label}: the cavity holds {v:.4f} mm^3, the silicone to mix {silicone:.4f} mm^3")


def check_cores(label, mold, solids):
    """Every core is located in its seat with the stated clearance (issue 13), by manifold3d on
    the assembled meshes: moved across its pull by 95 % of `core_clearance` (both ways of both
    axes) it meets no other part; moved by 5 % more than its reported travel in any direction
    (the clearance across; at most the clearance along the pull, towards its stop) it does,
    except upward for a core the report says its weight holds on its stop."""
    c = mold["core_clearance"] * 1e3
    for core in mold["cores"]:
        name = core["part"]
        if name not in solids:
            report(False, f"{label}: core {name} is in the assembly")
            continue
        others = manifold3d.Manifold.batch_boolean(
            [s for n, s in solids.items() if n != name], manifold3d.OpType.Add)
        pull = "xyz".index(core["pull"][1])
        worst_free, worst_blocked, ok = 0.0, float("inf"), True
        for k, axis in enumerate("xyz"):
            for sign in (-1.0, 1.0):
                key = ("-" if sign < 0 else "+") + axis
                t = core["travel"][key] * 1e3
                if k == pull and sign > 0 and core["held_by_weight"]:
                    ok &= axis == "y" and t > c
                    continue
                ok &= t <= c * (1 + 1e-6) and (k == pull or abs(t - c) < 1e-6)
                shift = [0.0, 0.0, 0.0]
                if k != pull:
                    shift[k] = sign * 0.95 * c
                    worst_free = max(worst_free, (solids[name].translate(shift) ^ others).volume())
                shift[k] = sign * (t + 0.05 * c)
                worst_blocked = min(worst_blocked, (solids[name].translate(shift) ^ others).volume())
        report(
            ok and worst_free <= 1e-6 and worst_blocked > 1e-6,
            f"{label}: core {name} ({core['kind']}, pulled {core['pull']}) is located: free {0.95 * c:.3f} mm across "
            f"(overlap {worst_free:.2e} mm^3), stopped 5 % beyond its travel in every held direction "
            f"(least overlap {worst_blocked:.2e} mm^3)",
        )


def expected_holes(mold, design):
    """The SMA anchors' holes of the part `mold` casts, from the design's own report (each
    segment's `anchors[].hole`, placed at each copy's offset for a body), in the mold's frame:
    turned over about the bond plane for a bonded top piece (y -> 2 s - y, z -> -z) and clipped
    to the piece (y <= s). Boxes (lo, hi), mm."""
    bond = mold.get("bond")
    name = bond["of"] if bond else mold["name"]
    segments = {s["name"]: s for s in design.get("segments", [])}
    bodies = {b["name"]: b for b in (design.get("body") or design.get("bodies") or [])}
    if name in segments:
        copies = [(segments[name], 0.0)]
    elif name in bodies:
        b = bodies[name]
        if b.get("copies"):
            copies = [(segments[c["segment"]], c["offset"]) for c in b["copies"]]
        else:
            copies = [(segments[b["segment"]], dx) for dx in b["segment_offsets"]]
    else:
        return None
    out = []
    for seg, dx in copies:
        for a in seg.get("anchors") or []:
            h = a.get("hole")
            if not h or h.get("center") is None:
                continue
            c, s = np.array(h["center"]) * 1e3, np.array(h["size"]) * 1e3
            c[0] += dx * 1e3
            lo, hi = c - s / 2, c + s / 2
            if bond:
                plane = bond["plane"] * 1e3
                if bond["turned"]:
                    lo, hi = (np.array([lo[0], 2 * plane - hi[1], -hi[2]]), np.array([hi[0], 2 * plane - lo[1], -lo[2]]))
                hi[1] = min(hi[1], plane)
                if hi[1] <= lo[1] + 1e-9:
                    continue
            out.append((lo, hi))
    return out


def check_anchor_pins(label, mold, solids, cavity, design):
    """Every SMA anchor hole of the design is formed by a pin: the report's pins are at the
    holes the design report gives, and in the assembly the cavity excludes each hole's volume,
    which the pin fills."""
    expected = expected_holes(mold, design)
    pins = mold.get("anchor_pins", [])
    if expected is None:
        report(False, f"{label}: the design report has the part this mold casts")
        return
    matched = 0
    for lo, hi in expected:
        if any(np.abs(np.array(p["at"]) * 1e3 - (lo + hi) / 2).max() < 1e-3
               and np.abs(np.array(p["size"]) * 1e3 - (hi - lo)).max() < 1e-3 for p in pins):
            matched += 1
    # Holes the mold does not form are named in a note (to pierce by hand).
    unformed = sum(int(n.split(" ")[0]) for n in mold["notes"] if "SMA anchor hole(s) not formed" in n)
    report(
        matched == len(pins) and matched + unformed == len(expected),
        f"{label}: the {len(pins)} anchor pins are at the design's anchor holes ({matched} of {len(expected)} "
        f"matched, {unformed} noted as not formed)",
    )
    for p in pins:
        c, s = np.array(p["at"]) * 1e3, np.array(p["size"]) * 1e3
        hole = manifold3d.Manifold.cube(list(s)).translate(list(c - s / 2))
        in_cavity = (cavity ^ hole).volume()
        pin = solids.get(p["part"])
        filled = (pin ^ hole).volume() if pin is not None else 0.0
        # The assembly is in f32 metres: about 1e-5 mm on each face of a 0.6 mm hole.
        report(
            in_cavity < 1e-3 * hole.volume() and rel(filled, hole.volume()) < 1e-3,
            f"{label}: anchor `{p['anchor']}`'s hole ({hole.volume():.4f} mm^3) is outside the cavity "
            f"({in_cavity:.2e} mm^3 of it cast) and filled by its pin `{p['part']}` ({filled:.4f} mm^3)",
        )
        # The pin comes out along its pull direction: the box it sweeps (its bounding box, run
        # 50 mm out that way) meets no other part.
        axis, sign = "xyz".index(p["pull"][1]), 1.0 if p["pull"][0] == "+" else -1.0
        lo_b, hi_b = np.array(pin.bounding_box()[:3]), np.array(pin.bounding_box()[3:])
        sweep_lo, sweep_hi = lo_b.copy(), hi_b.copy()
        if sign > 0:
            sweep_hi[axis] += 50.0
        else:
            sweep_lo[axis] -= 50.0
        sweep = manifold3d.Manifold.cube(list(sweep_hi - sweep_lo)).translate(list(sweep_lo))
        others = [v for n, v in solids.items() if n != p["part"]]
        blocked = max([(o ^ sweep).volume() for o in others] + [0.0])
        report(blocked < 1e-9, f"{label}: pin `{p['part']}` pulls out along {p['pull']} ({blocked:.2e} mm^3 in the way)")


def runs(mesh, origins, axis):
    """Per ray from `origins` along +axis: the lengths of the material runs it crosses, or None
    where it meets a slanted face (a cone's, where a grazing chord is no wall) or passes too near
    an edge to tell. The crossings are found directly (barycentric coordinates of the ray's point
    in each triangle projected along the axis), with numpy."""
    a, b = (axis + 1) % 3, (axis + 2) % 3
    tri = mesh.triangles
    pu, pv = tri[:, :, a], tri[:, :, b]
    area = (pu[:, 1] - pu[:, 0]) * (pv[:, 2] - pv[:, 0]) - (pu[:, 2] - pu[:, 0]) * (pv[:, 1] - pv[:, 0])
    keep = np.abs(area) > 1e-12
    pu, pv, area, along = pu[keep], pv[keep], area[keep], tri[keep][:, :, axis]
    normal = mesh.face_normals[keep]
    out = []
    for o in origins:
        u, v = o[a], o[b]
        w = np.stack(
            [
                ((pu[:, k] - pu[:, j]) * (v - pv[:, j]) - (pv[:, k] - pv[:, j]) * (u - pu[:, j])) / area
                for j, k in ((1, 2), (2, 0), (0, 1))
            ],
            axis=1,
        )
        hit = np.all(w >= -1e-12, axis=1)
        if np.any(w[hit] < 1e-7) or np.any(np.abs(normal[hit, axis]) < 1 - 1e-6):
            out.append(None)
            continue
        t = np.sort((w[hit] * along[hit]).sum(axis=1))
        out.append(None if len(t) % 2 else list(t[1::2] - t[0::2]))
    return out


def check_walls(label, parts, mold):
    limit = mold["printed_wall"] * 1e3
    rng = np.random.default_rng(13)
    for p in mold["parts"]:
        wall = p.get("thinnest_wall")
        if p["role"] not in ("lower", "upper"):
            continue
        if wall is None or p["name"] not in parts:
            report(False, f"{label} {p['name']}: report.json gives its thinnest wall")
            continue
        mesh = parts[p["name"]]
        reported = wall["thickness"] * 1e3
        axis = "xyz".index(wall["axis"])
        lo, hi = mesh.bounds
        at_lo, at_hi = np.array(wall["at"][0]) * 1e3, np.array(wall["at"][1]) * 1e3
        origin = at_lo + np.array([0.4137, 0.4137, 0.4137]) * (at_hi - at_lo)
        origin[axis] = lo[axis] - 1.0
        through = runs(mesh, origin[None, :], axis)[0]
        report(
            through is not None and any(abs(r - reported) < 1e-3 for r in through),
            f"{label} {p['name']}: a ray through the reported thinnest wall ({reported:.3f} mm, between "
            f"{wall['between'][0]} and {wall['between'][1]}) measures it ({None if through is None else [round(float(r), 3) for r in through]})",
        )
        thinnest, clean = np.inf, 0
        for ax in range(3):
            origins = lo + rng.random((400, 3)) * (hi - lo)
            origins[:, ax] = lo[ax] - 1.0
            for r in runs(mesh, origins, ax):
                if r is not None:
                    clean += 1
                    thinnest = min([thinnest] + r)
        report(
            clean > 600 and thinnest >= reported - 1e-3 and reported >= limit - 1e-6,
            f"{label} {p['name']}: {clean} rays find no wall thinner than {reported:.3f} mm (thinnest they find "
            f"{thinnest:.3f} mm), the printed-wall minimum {limit:.3f} mm",
        )


def main():
    out = sys.argv[1]
    with open(os.path.join(out, "report.json")) as f:
        design = json.load(f)
    molds = design.get("molds", [])
    report(len(molds) > 0, f"{out}: report.json lists {len(molds)} molds")
    with tempfile.TemporaryDirectory() as work:
        for mold in molds:
            label = f"mold {mold['name']}"
            for p in mold["parts"]:
                check_part(
                    f"{label} {p['name']}",
                    os.path.join(out, p["stl"]),
                    os.path.join(out, p["scad"]),
                    p["volume"] * 1e9,
                    work,
                )
            check_assembly(label, os.path.join(out, f"{mold['name']}.mold.glb"), mold, design)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
