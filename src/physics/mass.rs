//! Mass, centre of mass and inertia tensor of a union of signed shapes (McHugh et al. 2009,
//! eqs. 7–10): each shape's central moments from [`Shape::gyration`], moved to the centre of
//! mass by the parallel-axis theorem, the sign applying to the whole term.

use serde::{Deserialize, Serialize};

use crate::model::Scalar;
use crate::shape::Shape;

/// Mass, centre of mass and inertia tensor of a union of signed prisms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassProperties<T> {
    /// kg
    pub mass: T,
    /// m: (x, y, z) of the centre of mass
    pub com: [T; 3],
    /// kg m², about the centre of mass, axes x, y, z: diagonal the moments, off-diagonal the
    /// negated products, `inertia[0][1] = I_xy = −Σ s_j m_j (xc_j − x̄)(yc_j − ȳ)`.
    pub inertia: [[T; 3]; 3],
}

/// The mass properties of `prisms` (any [`Shape`]s) at `density` (kg/m³).
///
/// A box's own inertia about its centroid is `m(h²+w²)/12` about x, `m(l²+w²)/12` about y
/// and `m(l²+h²)/12` about z, with `m = ρ h w l` its positive mass; its sign multiplies the
/// whole term, so a void subtracts exactly what a solid of its shape would add. All prisms
/// count, feet included. With zero net mass the centre of mass is not finite.
pub fn mass_properties<T: Scalar, S: Shape<T>>(prisms: &[S], density: f64) -> MassProperties<T> {
    let zero = T::constant(0.0);
    let rho = T::constant(density);
    let signed_mass = |p: &S| T::constant(p.sign()) * p.mass(rho);

    let mut mass = zero;
    let mut moment = [zero; 3];
    for p in prisms {
        let m = signed_mass(p);
        let c = p.centroid();
        mass = mass + m;
        moment[0] = moment[0] + m * c[0];
        moment[1] = moment[1] + m * c[1];
        moment[2] = moment[2] + m * c[2];
    }
    let com = [moment[0] / mass, moment[1] / mass, moment[2] / mass];

    let (mut ixx, mut iyy, mut izz) = (zero, zero, zero);
    let (mut ixy, mut ixz, mut iyz) = (zero, zero, zero);
    for p in prisms {
        let m = signed_mass(p);
        let c = p.centroid();
        let (dx, dy, dz) = (c[0] - com[0], c[1] - com[1], c[2] - com[2]);
        let g = p.gyration();
        ixx = ixx + m * (g[0] + dy * dy + dz * dz);
        iyy = iyy + m * (g[1] + dx * dx + dz * dz);
        izz = izz + m * (g[2] + dx * dx + dy * dy);
        // A shape symmetric about its central planes has no product of inertia about its centroid.
        ixy = ixy - m * dx * dy;
        ixz = ixz - m * dx * dz;
        iyz = iyz - m * dy * dz;
    }
    MassProperties { mass, com, inertia: [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]] }
}

/// The principal moments of inertia (eigenvalues of the symmetric tensor), ascending.
pub fn principal_moments(inertia: &[[f64; 3]; 3]) -> [f64; 3] {
    // Symmetrize so a tensor that is symmetric only to rounding gives the same answer
    // whichever triangle the solver reads.
    let m = nalgebra::Matrix3::from_fn(|i, j| 0.5 * (inertia[i][j] + inertia[j][i]));
    let eig = nalgebra::SymmetricEigen::new(m);
    let mut v = [eig.eigenvalues[0], eig.eigenvalues[1], eig.eigenvalues[2]];
    v.sort_by(f64::total_cmp);
    v
}

/// The largest |off-diagonal| term relative to the largest |diagonal| term: how far the
/// design's x, y, z axes are from principal axes (0 for a design mirrored in two planes).
/// 0 for the zero tensor, infinite when only off-diagonal terms are non-zero.
pub fn off_diagonal_ratio(inertia: &[[f64; 3]; 3]) -> f64 {
    let diag = (0..3).map(|i| inertia[i][i].abs()).fold(0.0, f64::max);
    let off =
        [(0, 1), (0, 2), (1, 2), (1, 0), (2, 0), (2, 1)].iter().map(|&(i, j)| inertia[i][j].abs()).fold(0.0, f64::max);
    if off == 0.0 {
        0.0
    } else {
        off / diag
    }
}
