//! Small dense linear algebra for shooting and continuation: vectors of
//! three components (the reduced unknowns `(x, v, s)`), Gaussian elimination
//! with partial pivoting for the (multiple-)shooting Newton systems, and the
//! null vector of an `n × (n + 1)` Jacobian (the tangent of a branch).
//!
//! Matrices are `Vec` of rows. The systems are small (two unknowns per
//! segment plus the parameters), so a dense solve costs nothing beside the
//! integrations that fill it.

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    dot(d, d).sqrt()
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// `u + ds·t` componentwise.
pub(crate) fn axpy(u: &[f64], ds: f64, t: &[f64]) -> Vec<f64> {
    u.iter().zip(t).map(|(a, b)| a + ds * b).collect()
}

/// Euclidean norm.
pub(crate) fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solve the square system `a z = b` by Gaussian elimination with partial
/// pivoting; `None` when a pivot vanishes or the solution is not finite.
/// One Newton step of a bordered system: the `n × (n + 1)` Jacobian `jac`
/// of the residuals `f`, with the row `border` and its residual `g` below,
/// solved for the correction `d` of `[jac; border] d = −[f; g]`. Refused
/// (with the reason) when the system is singular — `what` names it in the
/// message — or when the step is not finite or larger than 0.5 in any
/// component (a step that long has left the branch).
pub(crate) fn bordered_newton_step(
    mut jac: Vec<Vec<f64>>,
    border: &[f64],
    f: &[f64],
    g: f64,
    what: &str,
) -> Result<Vec<f64>, String> {
    jac.push(border.to_vec());
    let mut rhs: Vec<f64> = f.iter().map(|x| -x).collect();
    rhs.push(-g);
    let d = solve(jac, rhs).ok_or_else(|| format!("singular {what} Jacobian"))?;
    let size = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !size.is_finite() || size > 0.5 {
        return Err(format!("corrector step {size:.3e} too large"));
    }
    Ok(d)
}

pub(crate) fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    if a.len() != n || a.iter().any(|r| r.len() != n) {
        return None;
    }
    for c in 0..n {
        let piv = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        b.swap(c, piv);
        let pivot_row = a[c].clone();
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for (x, y) in a[r].iter_mut().zip(&pivot_row).skip(c) {
                *x -= f * y;
            }
            b[r] -= f * b[c];
        }
    }
    let mut z = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * z[k]).sum();
        z[r] = (b[r] - s) / a[r][r];
    }
    z.iter().all(|v| v.is_finite()).then_some(z)
}

/// The null vector `z` of the `n × (n + 1)` matrix `jac` with `row · z = 1`
/// (the bordered system `[jac; row] z = e_{n+1}`).
pub(crate) fn null_vector(jac: &[Vec<f64>], row: &[f64]) -> Option<Vec<f64>> {
    let mut a: Vec<Vec<f64>> = jac.to_vec();
    a.push(row.to_vec());
    let mut b = vec![0.0; a.len()];
    if let Some(last) = b.last_mut() {
        *last = 1.0;
    }
    solve(a, b)
}

/// `m^T`.
pub(crate) fn transpose(m: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let cols = m.first().map_or(0, Vec::len);
    (0..cols)
        .map(|c| m.iter().map(|r| r[c]).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_and_null_vector() {
        let a = vec![
            vec![2.0, 1.0, 0.0, 0.0],
            vec![1.0, 3.0, 1.0, 0.0],
            vec![0.0, 1.0, 4.0, 1.0],
            vec![0.0, 0.0, 1.0, 5.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b: Vec<f64> = a
            .iter()
            .map(|r| r.iter().zip(x).map(|(p, q)| p * q).sum())
            .collect();
        let z = solve(a.clone(), b).unwrap();
        for (p, q) in z.iter().zip(x) {
            assert!((p - q).abs() < 1e-14, "{z:?}");
        }
        let jac = vec![vec![1.0, 2.0, 3.0], vec![0.0, 1.0, 1.0]];
        let t = null_vector(&jac, &[0.0, 0.0, 1.0]).unwrap();
        let c = cross([1.0, 2.0, 3.0], [0.0, 1.0, 1.0]);
        // parallel to the cross product of the rows, scaled to t_s = 1
        for i in 0..3 {
            assert!((t[i] - c[i] / c[2]).abs() < 1e-14, "{t:?} {c:?}");
        }
        assert!(solve(vec![vec![0.0, 0.0], vec![0.0, 0.0]], vec![1.0, 1.0]).is_none());
        assert_eq!(transpose(&jac)[2], vec![3.0, 1.0]);
    }
}
