//! A body's mass properties and axial stiffness from its segments': copies laid end to end
//! along x, each at its own offset. Mass adds; the centre of mass is the mass-weighted mean;
//! the inertia tensor about the body's centre of mass is each copy's own (about its centre of
//! mass) plus the parallel-axis term `m (|d|² 1 − d dᵀ)`; the axial stiffness is the copies'
//! in series, `1/k = Σ 1/k_i` (joints assumed rigid and face to face, docs/physics.md).
//! Generic over [`Scalar`], so the joint solve of a body gets exact gradients.

use super::MassProperties;
use crate::model::Scalar;

/// The mass properties of copies `(properties, x offset)`.
pub fn assemble<T: Scalar>(copies: &[(MassProperties<T>, f64)]) -> MassProperties<T> {
    let zero = T::constant(0.0);
    let mut mass = zero;
    let mut moment = [zero; 3];
    for (p, dx) in copies {
        mass = mass + p.mass;
        let c = [p.com[0] + T::constant(*dx), p.com[1], p.com[2]];
        for k in 0..3 {
            moment[k] = moment[k] + p.mass * c[k];
        }
    }
    let com = moment.map(|m| m / mass);
    let mut inertia = [[zero; 3]; 3];
    for (p, dx) in copies {
        let d = [p.com[0] + T::constant(*dx) - com[0], p.com[1] - com[1], p.com[2] - com[2]];
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for i in 0..3 {
            for j in 0..3 {
                let shift = if i == j { d2 - d[i] * d[j] } else { zero - d[i] * d[j] };
                inertia[i][j] = inertia[i][j] + p.inertia[i][j] + p.mass * shift;
            }
        }
    }
    MassProperties { mass, com, inertia }
}

/// Springs in series: `1 / Σ 1/k_i`.
pub fn series_stiffness<T: Scalar>(ks: &[T]) -> T {
    let one = T::constant(1.0);
    let compliance = ks.iter().fold(T::constant(0.0), |c, &k| c + one / k);
    one / compliance
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PrismValues;
    use crate::physics::mass_properties;

    fn block(h: f64, w: f64, l: f64, xc: f64, yc: f64) -> PrismValues {
        PrismValues { sign: 1.0, foot: false, h, w, l, xc, yc, zc: 0.0 }
    }

    #[test]
    fn assembling_copies_equals_the_mass_properties_of_all_their_prisms() {
        // Two unlike segments side by side: a tall block and a flat one with a void.
        let a = vec![block(0.02, 0.01, 0.03, 0.0, 0.01)];
        let mut b = vec![block(0.01, 0.02, 0.02, 0.0, 0.005)];
        b.push(PrismValues { sign: -1.0, ..block(0.004, 0.01, 0.01, 0.002, 0.005) });
        let (da, db) = (-0.015, 0.01);
        let shifted =
            |v: &[PrismValues], dx: f64| v.iter().map(|p| PrismValues { xc: p.xc + dx, ..*p }).collect::<Vec<_>>();
        let mut all = shifted(&a, da);
        all.extend(shifted(&b, db));
        let whole = mass_properties(&all, 1070.0);
        let parts = assemble(&[(mass_properties(&a, 1070.0), da), (mass_properties(&b, 1070.0), db)]);
        assert!((parts.mass - whole.mass).abs() <= 1e-15 * whole.mass);
        for k in 0..3 {
            assert!((parts.com[k] - whole.com[k]).abs() <= 1e-15, "com {k}: {} vs {}", parts.com[k], whole.com[k]);
            for j in 0..3 {
                let scale = whole.inertia[0][0].abs().max(whole.inertia[1][1].abs());
                assert!((parts.inertia[k][j] - whole.inertia[k][j]).abs() <= 1e-12 * scale, "I[{k}][{j}]");
            }
        }
    }

    #[test]
    fn stiffnesses_in_series_add_compliances() {
        let k = series_stiffness(&[100.0, 100.0, 50.0]);
        assert!((k - 25.0).abs() < 1e-12, "{k}");
    }
}
