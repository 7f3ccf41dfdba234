//! Shared helpers of the integration tests: golden files and an independent solver.
#![allow(dead_code)] // each test binary uses a different part

use std::path::PathBuf;

use procrustes::nalgebra::{Matrix3, Matrix4, SymmetricEigen, Vector3};
use serde_json::Value;

pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden")
}

fn read(path: PathBuf) -> Value {
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

pub fn load(name: &str) -> Value {
    read(golden_dir().join(format!("{name}.json")))
}

/// The paper's example (Wang et al. 2014): the inputs the calculator's "Load example" shows, and
/// the figures the paper prints. The product's example is the one source the tests read.
pub fn paper() -> Value {
    read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../web/src/example/wang2014.json"))
}

pub fn points(v: &Value) -> Vec<[f64; 3]> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let c: Vec<f64> = p
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            [c[0], c[1], c[2]]
        })
        .collect()
}

pub fn vec3(v: &Value) -> [f64; 3] {
    points(&Value::Array(vec![v.clone()]))[0]
}

pub fn matrix(v: &Value) -> Matrix3<f64> {
    let r = points(v);
    Matrix3::from_fn(|i, j| r[i][j])
}

/// Horn's (1987) closed-form quaternion solution: the rotation that carries the centred points of
/// B onto those of A is the eigenvector of the largest eigenvalue of a 4×4 symmetric matrix. It
/// shares nothing with the SVD route, so agreement is a real cross-check. Returns (S, R, T) with
/// the least-squares scale in A's units, as the crate defines it.
pub fn horn(a: &[[f64; 3]], b: &[[f64; 3]], w: &[f64]) -> (f64, Matrix3<f64>, Vector3<f64>) {
    let sw: f64 = w.iter().sum();
    let centroid = |p: &[[f64; 3]]| {
        p.iter()
            .zip(w)
            .fold(Vector3::zeros(), |s, (x, &wi)| s + Vector3::from(*x) * wi)
            / sw
    };
    let (ca, cb) = (centroid(a), centroid(b));
    let mut s = Matrix3::zeros(); // Σ w b′ a′ᵀ
    for ((pa, pb), &wi) in a.iter().zip(b).zip(w) {
        s += (Vector3::from(*pb) - cb) * (Vector3::from(*pa) - ca).transpose() * wi;
    }
    let (sxx, sxy, sxz) = (s[(0, 0)], s[(0, 1)], s[(0, 2)]);
    let (syx, syy, syz) = (s[(1, 0)], s[(1, 1)], s[(1, 2)]);
    let (szx, szy, szz) = (s[(2, 0)], s[(2, 1)], s[(2, 2)]);
    #[rustfmt::skip]
    let n = Matrix4::new(
        sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,
        syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,
        szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,
        sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz,
    );
    let eig = SymmetricEigen::new(n);
    let k = eig.eigenvalues.imax();
    let q = eig.eigenvectors.column(k);
    let (q0, qx, qy, qz) = (q[0], q[1], q[2], q[3]);
    #[rustfmt::skip]
    let r = Matrix3::new(
        q0 * q0 + qx * qx - qy * qy - qz * qz, 2.0 * (qx * qy - q0 * qz), 2.0 * (qx * qz + q0 * qy),
        2.0 * (qy * qx + q0 * qz), q0 * q0 - qx * qx + qy * qy - qz * qz, 2.0 * (qy * qz - q0 * qx),
        2.0 * (qz * qx - q0 * qy), 2.0 * (qz * qy + q0 * qx), q0 * q0 - qx * qx - qy * qy + qz * qz,
    );
    let (mut num, mut den) = (0.0, 0.0);
    for ((pa, pb), &wi) in a.iter().zip(b).zip(w) {
        let (da, db) = (Vector3::from(*pa) - ca, Vector3::from(*pb) - cb);
        num += wi * da.dot(&(r * db));
        den += wi * db.norm_squared();
    }
    let scale = num / den;
    (scale, r, ca - r * cb * scale)
}
