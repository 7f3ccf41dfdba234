//! The linearised model of one point and the normal equations.

use nalgebra::{Matrix3, Vector3};

use super::result::{Adjustment, Jac};
use crate::rotation::CardanAngles;

/// Radians per degree: the angle columns of the Jacobians in the API's units.
pub(crate) const RAD_PER_DEG: f64 = core::f64::consts::PI / 180.0;

/// `∂e/∂x` (angles in radians) for a point whose lever from the centre is `d = b − c_B`:
/// columns `I`, `E_k × (S·R·d)` and `R·d`, where `E` is the Cardan rate matrix (`dR = [E·dε]×·R`).
pub(crate) fn point_jacobian(r: &Matrix3<f64>, rate: &Matrix3<f64>, s: f64, d: &Vector3<f64>) -> Jac {
    let rd = r * d;
    let q = rd * s;
    let mut j = Jac::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    for k in 0..3 {
        j.set_column(3 + k, &rate.column(k).cross(&q));
    }
    j.set_column(6, &rd);
    j
}

/// `∂(S·R·(b − c_B) + c_A + t)/∂x` of a point `b` in the API's units (angles in degrees).
pub(crate) fn jacobian(adj: &Adjustment, b: &Vector3<f64>) -> Jac {
    let p = &adj.parameters;
    let angles = CardanAngles {
        x: p[3],
        y: p[4],
        z: p[5],
    };
    let d = b - Vector3::from(adj.centre_b);
    let mut j = point_jacobian(&adj.transform.rotation, &angles.rate_matrix(), p[6], &d);
    for k in 3..6 {
        let c = j.column(k) * RAD_PER_DEG;
        j.set_column(k, &c);
    }
    j
}
