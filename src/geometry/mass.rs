//! Mass properties of a closed triangle mesh by the divergence theorem: each triangle and a
//! reference point span a signed tetrahedron, and volume, first and second moments are sums
//! over those tetrahedra. The result uses [`physics::MassProperties`]'s conventions (inertia
//! about the centre of mass, off-diagonal terms the negated products), so it can be compared
//! term by term with the closed forms.

use super::mesh::Mesh;
use crate::physics::MassProperties;

/// Volume (as `mass`, density 1), centroid and inertia tensor of the solid `mesh` bounds.
///
/// The tetrahedra share the centre of the bounding box as their apex, which keeps the sums
/// well conditioned wherever the solid sits. For tetrahedron `(0, a, b, c)` (relative to the
/// apex) of signed volume `v = a · (b × c) / 6`: the first moment is `v (a + b + c) / 4` and
/// `∫ x xᵀ dV = v / 20 · (a aᵀ + b bᵀ + c cᵀ + s sᵀ)` with `s = a + b + c`.
pub fn mass_properties(mesh: &Mesh) -> MassProperties<f64> {
    let (lo, hi) = mesh.bounds().unwrap_or(([0.0; 3], [0.0; 3]));
    let r = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
    let mut volume = 0.0;
    let mut first = [0.0; 3];
    let mut second = [[0.0; 3]; 3];
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t).map(|p| [p[0] - r[0], p[1] - r[1], p[2] - r[2]]);
        let v = (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]))
            / 6.0;
        volume += v;
        let s = [a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]];
        for i in 0..3 {
            first[i] += v * s[i] / 4.0;
            for j in 0..3 {
                second[i][j] += v / 20.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j]);
            }
        }
    }
    let d = first.map(|m| m / volume);
    // Second moments about the centroid, then I = tr(C)·1 − C.
    let mut central = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            central[i][j] = second[i][j] - volume * d[i] * d[j];
        }
    }
    let trace = central[0][0] + central[1][1] + central[2][2];
    let mut inertia = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            inertia[i][j] = if i == j { trace - central[i][i] } else { -central[i][j] };
        }
    }
    MassProperties { mass: volume, com: [r[0] + d[0], r[1] + d[1], r[2] + d[2]], inertia }
}
