//! Section areas of a smooth solid straight from its field: the plane x = x₀ cut on a square
//! grid in (y, z), marching squares with every crossing moved onto the contour (regula falsi
//! along its grid edge), the inside of each cell a polygon summed by the shoelace formula. The
//! polygon's corners lie on the section's boundary, so the area's error is the chords'
//! (second order in the spacing), like a section of the surface mesh, without meshing the
//! solid a second time.
//!
//! Deterministic: cells in grid order, each crossing computed from its edge's lower node.

use super::sdf::SmoothField;

/// Cells per side of a culling block (a block whose corner value exceeds its diagonal is
/// wholly inside or outside: the field is 1-Lipschitz).
const BLOCK: usize = 4;

/// Regula falsi steps placing a crossing on the contour.
const ROOT_STEPS: usize = 8;

/// The area of the section x = `x` of `field`'s solid, which lies within `lo..hi` in (y, z),
/// on a grid of spacing `h`, m².
pub fn section_area(field: &SmoothField, x: f64, lo: [f64; 2], hi: [f64; 2], h: f64) -> f64 {
    let mut origin = [0.0; 2];
    let mut n = [0usize; 2];
    for k in 0..2 {
        let c = 0.5 * (lo[k] + hi[k]);
        let steps = ((0.5 * (hi[k] - lo[k]) + 2.0 * h) / h).ceil() as usize;
        n[k] = 2 * steps + 1;
        origin[k] = c - steps as f64 * h;
    }
    let node = |j: usize, k: usize| [x, origin[0] + h * j as f64, origin[1] + h * k as f64];
    let local = field.near([x, origin[0], origin[1]], node(n[0] - 1, n[1] - 1), 2.0 * h);
    let f = |p: [f64; 3]| local.distance(p);
    // The field at every node (far from the contour only its sign).
    let mut values = vec![f64::NAN; n[0] * n[1]];
    let at = |j: usize, k: usize| j + n[0] * k;
    let diagonal = h * BLOCK as f64 * 2f64.sqrt();
    for bk in 0..(n[1] - 1).div_ceil(BLOCK) {
        for bj in 0..(n[0] - 1).div_ceil(BLOCK) {
            let (j0, k0) = (bj * BLOCK, bk * BLOCK);
            let (j1, k1) = ((j0 + BLOCK).min(n[0] - 1), (k0 + BLOCK).min(n[1] - 1));
            let corner = f(node(j0, k0));
            let near = corner.abs() <= diagonal;
            for k in k0..=k1 {
                for j in j0..=j1 {
                    let v = &mut values[at(j, k)];
                    if near && (v.is_nan() || v.abs() == f64::MAX) {
                        *v = f(node(j, k));
                    } else if v.is_nan() {
                        *v = f64::MAX.copysign(corner);
                    }
                }
            }
        }
    }
    // The crossing on the edge from node a to node b (a the lower), on the contour.
    let crossing = |a: (usize, usize), b: (usize, usize)| -> [f64; 2] {
        let (pa, pb) = (node(a.0, a.1), node(b.0, b.1));
        let (mut fa, mut fb) = (values[at(a.0, a.1)], values[at(b.0, b.1)]);
        let (mut ta, mut tb) = (0.0, 1.0);
        let mut t = fa / (fa - fb);
        for _ in 0..ROOT_STEPS {
            let p = [x, pa[1] + t * (pb[1] - pa[1]), pa[2] + t * (pb[2] - pa[2])];
            let ft = f(p);
            if ft.abs() <= 1e-12 * h {
                break;
            }
            // Illinois: halve the stale end's value so the bracket shrinks from both sides.
            if (ft < 0.0) == (fa < 0.0) {
                ta = t;
                fa = ft;
                fb *= 0.5;
            } else {
                tb = t;
                fb = ft;
                fa *= 0.5;
            }
            t = ta + (tb - ta) * fa / (fa - fb);
        }
        [pa[1] + t * (pb[1] - pa[1]), pa[2] + t * (pb[2] - pa[2])]
    };
    let mut full = 0usize;
    let mut partial = 0.0;
    for k in 0..n[1] - 1 {
        for j in 0..n[0] - 1 {
            // Corners counter-clockwise in (y, z).
            let corners = [(j, k), (j + 1, k), (j + 1, k + 1), (j, k + 1)];
            let inside = corners.map(|(a, b)| values[at(a, b)] < 0.0);
            match inside.iter().filter(|&&i| i).count() {
                0 => continue,
                4 => {
                    full += 1;
                    continue;
                }
                _ => {}
            }
            let mut polygon: Vec<[f64; 2]> = Vec::with_capacity(6);
            for c in 0..4 {
                let (a, b) = (corners[c], corners[(c + 1) % 4]);
                if inside[c] {
                    let p = node(a.0, a.1);
                    polygon.push([p[1], p[2]]);
                }
                if inside[c] != inside[(c + 1) % 4] {
                    polygon.push(if a < b { crossing(a, b) } else { crossing(b, a) });
                }
            }
            let m = polygon.len();
            partial += 0.5
                * (0..m)
                    .map(|i| {
                        let (p, q) = (polygon[i], polygon[(i + 1) % m]);
                        (p[0] - origin[0]) * (q[1] - origin[1]) - (p[1] - origin[1]) * (q[0] - origin[0])
                    })
                    .sum::<f64>();
        }
    }
    full as f64 * h * h + partial
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::smooth::sdf::RoundedBox;

    #[test]
    fn the_section_of_a_rounded_box_is_a_rounded_rectangle() {
        let (b, c, r) = (6e-3, 4e-3, 1e-3);
        let field = SmoothField {
            positive: vec![RoundedBox { lo: [-5e-3, -0.5 * b, -0.5 * c], hi: [5e-3, 0.5 * b, 0.5 * c], radius: r }],
            fillets: vec![r],
            voids: Vec::new(),
            fillet: r,
            rim: 0.0,
            ..Default::default()
        };
        let exact = b * c - (4.0 - std::f64::consts::PI) * r * r;
        let h = r / 4.0;
        let a = section_area(&field, 0.3e-3, [-0.5 * b, -0.5 * c], [0.5 * b, 0.5 * c], h);
        assert!((a - exact).abs() <= 2e-3 * exact, "{a} vs {exact}");
        let finer = section_area(&field, 0.3e-3, [-0.5 * b, -0.5 * c], [0.5 * b, 0.5 * c], 0.5 * h);
        assert!((finer - exact).abs() <= 0.3 * (a - exact).abs(), "not second order: {finer} {a} {exact}");
    }
}
