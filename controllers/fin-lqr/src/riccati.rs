//! The continuous algebraic Riccati equation AᵀX + XA − XBR⁻¹BᵀX + Q = 0.
//!
//! nalgebra's Schur decomposition cannot reorder eigenvalues, so the stable invariant
//! subspace of the Hamiltonian is found with the matrix sign function (Roberts 1971;
//! Byers 1987, with determinant scaling), then refined by Newton–Kleinman iterations
//! (Kleinman 1968), each a Lyapunov solve, until the residual stops falling.

use nalgebra::DMatrix;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CareError {
    #[error("dimensions do not agree: {0}")]
    Shape(String),
    #[error("R is not positive definite")]
    RNotPositive,
    #[error("the Hamiltonian has eigenvalues on the imaginary axis: (A, B) is not stabilizable or (A, Q) has unobservable modes on the axis")]
    ImaginaryAxis,
    #[error("the solution does not stabilize A - BK (largest closed-loop real part {0:e}): (A, B) is not stabilizable")]
    NotStabilizing(f64),
    #[error("the solve for X failed")]
    Singular,
}

/// The stabilizing solution X and the gain K = R⁻¹BᵀX.
#[derive(Debug, Clone)]
pub struct Care {
    pub x: DMatrix<f64>,
    pub k: DMatrix<f64>,
    /// ‖AᵀX + XA − XBR⁻¹BᵀX + Q‖_F / max(1, ‖Q‖_F + ‖AᵀX‖_F)
    pub relative_residual: f64,
}

pub fn residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let rinv = r.clone().try_inverse().unwrap_or_else(|| DMatrix::zeros(r.nrows(), r.ncols()));
    let res = a.transpose() * x + x * a - x * b * &rinv * b.transpose() * x + q;
    let scale =
        (q.norm() + (a.transpose() * x).norm() + (x * b * &rinv * b.transpose() * x).norm())
            .max(1e-300);
    res.norm() / scale
}

/// Solves AᵀX + XA + C = 0 by the Kronecker form (sizes here are small).
fn lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let mut m = DMatrix::<f64>::zeros(n * n, n * n);
    // vec(AᵀX + XA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(X), column-major vec.
    for i in 0..n {
        for j in 0..n {
            let row = i + j * n;
            for k in 0..n {
                m[(row, k + j * n)] += a[(k, i)];
                m[(row, i + k * n)] += a[(k, j)];
            }
        }
    }
    let rhs = DMatrix::from_iterator(n * n, 1, (0..n * n).map(|idx| -c[(idx % n, idx / n)]));
    let sol = m.lu().solve(&rhs)?;
    let x = DMatrix::from_fn(n, n, |i, j| sol[(i + j * n, 0)]);
    Some((&x + x.transpose()) * 0.5)
}

pub fn solve(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Care, CareError> {
    let n = a.nrows();
    let m = b.ncols();
    if a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(CareError::Shape(format!(
            "A {:?}, B {:?}, Q {:?}, R {:?}",
            a.shape(),
            b.shape(),
            q.shape(),
            r.shape()
        )));
    }
    let rsym = (r + r.transpose()) * 0.5;
    let chol = rsym.clone().cholesky().ok_or(CareError::RNotPositive)?;
    let rinv = chol.inverse();
    let g = b * &rinv * b.transpose();
    let qs = (q + q.transpose()) * 0.5;
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&qs));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    // Sign iteration with determinant scaling.
    let mut z = h.clone();
    let mut converged = false;
    for _ in 0..200 {
        let zi = z.clone().try_inverse().ok_or(CareError::ImaginaryAxis)?;
        let det = z.clone().lu().determinant().abs();
        let c = if det > 0.0 && det.is_finite() { det.powf(-1.0 / (2 * n) as f64) } else { 1.0 };
        let next = (&z * c + zi / c) * 0.5;
        let change = (&next - &z).norm() / next.norm().max(1e-300);
        z = next;
        if !z.iter().all(|v| v.is_finite()) {
            return Err(CareError::ImaginaryAxis);
        }
        if change < 1e-13 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(CareError::ImaginaryAxis);
    }
    let w11 = z.view((0, 0), (n, n)).into_owned();
    let w12 = z.view((0, n), (n, n)).into_owned();
    let w21 = z.view((n, 0), (n, n)).into_owned();
    let w22 = z.view((n, n), (n, n)).into_owned();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(&w22 + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(&w11 + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-&w21));
    let svd = lhs.svd(true, true);
    let mut x = svd.solve(&rhs, 1e-14).map_err(|_| CareError::Singular)?;
    x = (&x + x.transpose()) * 0.5;
    // Newton–Kleinman refinement.
    let mut best = residual(a, b, &qs, &rsym, &x);
    for _ in 0..20 {
        let k = &rinv * b.transpose() * &x;
        let ac = a - b * &k;
        let c = &qs + k.transpose() * &rsym * &k;
        let Some(xn) = lyapunov(&ac, &c) else { break };
        let rn = residual(a, b, &qs, &rsym, &xn);
        if !(rn < best) {
            break;
        }
        x = xn;
        best = rn;
        if best < 1e-15 {
            break;
        }
    }
    let k = &rinv * b.transpose() * &x;
    let ac = a - b * &k;
    let worst = ac.complex_eigenvalues().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if !(worst < 0.0) {
        return Err(CareError::NotStabilizing(worst));
    }
    Ok(Care { x, k, relative_residual: best })
}

#[cfg(test)]
mod tests {
    use super::*;

    const RESIDUAL_TOL: f64 = 1e-9; // relative (issue requirement)

    #[test]
    fn double_integrator() {
        // A = [[0,1],[0,0]], B = [0;1], Q = I, R = 1: K = [1, √3] (textbook closed form).
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let s = solve(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
        assert!(
            (s.k[(0, 0)] - 1.0).abs() < 1e-12 && (s.k[(0, 1)] - 3f64.sqrt()).abs() < 1e-12,
            "{}",
            s.k
        );
        assert!(s.relative_residual < RESIDUAL_TOL);
    }

    #[test]
    fn lightly_damped_oscillators_with_rank_one_weights() {
        // Like the ship model: two lightly damped modes, Q = cᵀc of one output.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.2, -0.05, 0.0, 0.3, -4.0, 0.0, -0.1],
        );
        let b = DMatrix::from_row_slice(4, 1, &[0.0, 0.0, 0.0, 1e-3]);
        let c = DMatrix::from_row_slice(1, 4, &[1.0, -1.0, 0.0, 0.0]);
        let s =
            solve(&a, &b, &(c.transpose() * &c * 1e4), &DMatrix::from_element(1, 1, 1e-6)).unwrap();
        assert!(s.relative_residual < RESIDUAL_TOL, "{}", s.relative_residual);
    }

    #[test]
    fn an_unstabilizable_system_is_an_error_not_a_gain() {
        // An unstable mode that B cannot reach.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        assert!(solve(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).is_err());
    }

    #[test]
    fn r_must_be_positive() {
        let a = DMatrix::identity(1, 1);
        assert_eq!(
            solve(&a, &a, &a, &DMatrix::from_element(1, 1, -1.0)).unwrap_err(),
            CareError::RNotPositive
        );
    }
}
