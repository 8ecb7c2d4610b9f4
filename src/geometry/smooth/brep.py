def rounded_box(lo, hi, r):
    """The box lo..hi (mm) with its 12 edges filleted at r: the smooth solid's rounded box.

    A radius of half the box's smallest side leaves no flat between the fillets, which
    OpenCASCADE cannot fillet; such a box is filleted at FULL_ROUND of that instead.
    """
    size = [b - a for a, b in zip(lo, hi)]
    solid = cq.Solid.makeBox(*size, pnt=cq.Vector(*lo))
    r = min(r, FULL_ROUND * 0.5 * min(size))
    return solid.fillet(r, solid.Edges()) if r > 0 else solid


def _faces(shapes):
    return [cq.Compound.makeCompound(s.Faces()) for s in shapes]


def _on(faces, point):
    vertex = cq.Vertex.makeVertex(*point)
    return [i for i, f in enumerate(faces) if f.distance(vertex) <= TOLERANCE]


def _where(edge):
    return tuple(round(c, 6) for c in edge.positionAt(0.5).toTuple())


def _smooth_edge(solid, edge):
    """Whether the two faces of solid along edge meet tangentially there (a seam between two
    boxes of the same section end to end: nothing to fillet)."""
    p = edge.positionAt(0.5)
    faces = edge.ancestors(solid, "Face").Faces()
    if len(faces) != 2:
        return False
    n = [f.normalAt(p) for f in faces]
    return n[0].dot(n[1]) > 1 - 1e-6


def _meeting(solid, faces_a, faces_b, skip):
    """The edges of solid where two pieces meet, each with the index in faces_a of the later
    piece: edges whose middle lies on two of faces_a (faces_b None), or on one of faces_a and
    one of faces_b, and where the solid's faces meet at an angle."""
    out = []
    for edge in solid.Edges():
        if _where(edge) in skip or _smooth_edge(solid, edge):
            continue
        p = edge.positionAt(0.5).toTuple()
        a = _on(faces_a, p)
        if (faces_b is None and len(a) >= 2) or (faces_b is not None and a and _on(faces_b, p)):
            out.append((edge, max(a)))
    return out


def _chains(edges):
    """The edges grouped into chains joined end to end."""
    ends = [{tuple(round(c, 6) for c in v.toTuple()) for v in (e.startPoint(), e.endPoint())} for e in edges]
    group = list(range(len(edges)))

    def root(i):
        while group[i] != i:
            i = group[i]
        return i

    for i in range(len(edges)):
        for j in range(i):
            if ends[i] & ends[j]:
                group[root(i)] = root(j)
    chains = {}
    for i, e in enumerate(edges):
        chains.setdefault(root(i), []).append(e)
    return list(chains.values())


def _try_fillet(solid, radius, edges, grows):
    try:
        out = solid.fillet(radius, edges)
    except Exception:  # noqa: BLE001 (OpenCASCADE raises StdFail_NotDone and others)
        return None
    if not out.isValid() or (out.Volume() > solid.Volume()) != grows:
        return None
    return out


def fillet_where_they_meet(solid, radii, faces_a, faces_b, grows):
    """Fillet the edges where pieces meet, each at radii[the later piece]: all of one radius at
    once if OpenCASCADE can, else chain by chain, else edge by edge. Returns the solid and the
    edges it could not fillet."""
    failed = set()
    while True:
        meeting = [(e, radii[i]) for e, i in _meeting(solid, faces_a, faces_b, failed) if radii[i] > 0]
        if not meeting:
            break
        radius = max(r for _, r in meeting)
        edges = [e for e, r in meeting if r == radius]
        for group in [edges] + _chains(edges) + [[e] for e in edges]:
            out = _try_fillet(solid, radius, group, grows)
            if out is not None:
                solid = out
                break
        else:
            failed.update(_where(e) for e in edges)
    return solid, sorted(failed)


def smooth_solid(positive, voids, rim):
    """The smooth solid: the rounded positive boxes unioned, the concave edges where two meet
    filleted (each box's fillet radius where it meets the boxes before it), the rounded voids
    cut, and the rims where a void opens through the outer surface rounded at `rim`. Boxes are
    (name, lo, hi, radius, fillet) and (name, lo, hi, radius), mm."""
    solids = [rounded_box(lo, hi, r) for _, lo, hi, r, _ in positive]
    holes = [rounded_box(lo, hi, r) for _, lo, hi, r in voids]
    solid = solids[0].fuse(*solids[1:]).clean() if len(solids) > 1 else solids[0]
    fillets = [k for *_, k in positive]
    solid, unfilleted = fillet_where_they_meet(solid, fillets, _faces(solids), None, True)
    if holes:
        solid = solid.cut(*holes).clean()
        rims = [rim] * len(holes)
        solid, unrounded = fillet_where_they_meet(solid, rims, _faces(holes), _faces(solids), False)
        unfilleted += unrounded
    for where in unfilleted:
        print(f"not filleted (OpenCASCADE could not): the edge through {where}")
    return solid


def face_kinds(shape):
    """How many faces of each kind (PLANE, CYLINDER, TORUS, SPHERE, BSPLINE, ...) shape has."""
    kinds = {}
    for f in shape.Faces():
        kinds[f.geomType()] = kinds.get(f.geomType(), 0) + 1
    return dict(sorted(kinds.items()))


def cut_to(solid, lo, hi):
    """solid cut hard by the planes x = lo and x = hi (mm): its flat end faces."""
    bb = solid.BoundingBox()
    pad = max(bb.xlen, bb.ylen, bb.zlen) + 1.0
    slab = cq.Solid.makeBox(hi - lo, bb.ylen + 2 * pad, bb.zlen + 2 * pad, pnt=cq.Vector(lo, bb.ymin - pad, bb.zmin - pad))
    return solid.intersect(slab).clean()


def smooth_body(parts):
    """The smooth solid of segments: each part (dx, slab, rim, join, positive, voids) built by
    smooth_solid, cut by its slab's planes, moved to dx; the parts fused (a hard union: the
    same section on both sides of a joint continues flush), and where a part joins the one
    before it with a fillet (join > 0), the concave edges where the two meet filleted. A part
    built once is reused for every segment with the same recipe."""
    built = {}
    solid = None
    for dx, slab, rim, join, positive, voids in parts:
        key = repr((slab, rim, positive, voids))
        if key not in built:
            part = smooth_solid(positive, voids, rim)
            built[key] = cut_to(part, *slab) if slab is not None else part
        part = built[key].translate(cq.Vector(dx, 0, 0))
        if solid is None:
            solid = part
            continue
        joined = solid.fuse(part).clean()
        if join > 0:
            joined, unfilleted = fillet_where_they_meet(joined, [join], _faces([solid]), _faces([part]), True)
            for where in unfilleted:
                print(f"not filleted (OpenCASCADE could not): the edge through {where}")
        solid = joined
    return solid
