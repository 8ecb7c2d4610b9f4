// Puts the laid-flat STL parts of a softbot mold back together, for pictures (render.sh).
// Each part is [stl file, its `to_print_bed` matrix from report.json (4x4, m), role]; the
// matrix is inverted to take the printed part (mm) back to the part's frame (y up), which is
// then turned z up. `lift` (mm) raises the upper half for an exploded view; `section` cuts
// the mold open along the plane z = `cut_z` (mm, the part's frame; the front half, z > cut_z,
// is removed).

function rot(m) = [for (i = [0:2]) [m[i][0], m[i][1], m[i][2]]];
function shift_mm(m) = [for (i = [0:2]) 1000 * m[i][3]];
function transposed(r) = [for (j = [0:2]) [for (i = [0:2]) r[i][j]]];
// p_bed = R p + t  =>  p = R^T (p_bed - t).
function from_bed(m) = let(rt = transposed(rot(m)), s = -(rt * shift_mm(m)))
    [[rt[0][0], rt[0][1], rt[0][2], s[0]],
     [rt[1][0], rt[1][1], rt[1][2], s[1]],
     [rt[2][0], rt[2][1], rt[2][2], s[2]],
     [0, 0, 0, 1]];

function colour(role) = role == "lower" ? [0.62, 0.64, 0.68]
    : role == "upper" ? [0.80, 0.81, 0.84]
    : [0.25, 0.45, 0.90];

module placed(p, lift) {
    translate([0, p[2] == "upper" ? lift : 0, 0]) multmatrix(from_bed(p[1])) import(p[0], convexity = 10);
}

module assembly(parts, lift = 0, section = false, cut_z = 0) {
    rotate([90, 0, 0]) // the part's frame has y up
        for (p = parts) color(colour(p[2])) render(convexity = 10) difference() {
            placed(p, lift);
            if (section) translate([-1000, -1000, cut_z]) cube([2000, 2000, 1000]);
        }
}
