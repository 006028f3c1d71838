//! The involute function inv α = tan α − α and its inverse (angles in rad), a
//! leaf that the geometry and the tooth form share.

/// Involute function inv α = tan α − α.
pub fn inv(a: f64) -> f64 {
    a.tan() - a
}

/// Inverse of the involute function by Newton's method (0 ≤ v < ~1.5).
pub fn inv_inverse(v: f64) -> f64 {
    if v <= 0.0 {
        return 0.0;
    }
    let mut a = (3.0 * v).cbrt().min(1.4);
    for _ in 0..60 {
        let t = a.tan();
        let da = (t - a - v) / (t * t);
        a -= da;
        if da.abs() < 1e-15 {
            break;
        }
    }
    a
}
