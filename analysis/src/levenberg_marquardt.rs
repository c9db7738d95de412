//! Levenberg-Marquardt for small weighted nonlinear least-squares problems.
//!
//! Minimises chi2(p) = sum_i w_i (y_i - f(x_i; p))^2 over a handful of parameters p,
//! with Marquardt's scaling: each trial step solves
//! ```text
//! (J^T W J + lambda diag(J^T W J)) delta = J^T W r,   r_i = y_i - f(x_i; p),
//! ```
//! lambda is divided by 10 after a step that lowers chi2 and multiplied by 10 after one
//! that does not (or that leaves the model's domain). Convergence is declared when an
//! accepted step changes every parameter by less than `x_tol` relative to its size, or
//! when no step lowers chi2 any more (lambda grew past 1e16) while the scaled gradient
//! |g_k| |p_k| / chi2 is below `gradient_tol` for every k (a minimum to round-off).
//! Anything else (iteration limit, stuck away from a minimum) is reported as not converged.

/// A model f(x; p): returns f and fills `grad` with df/dp_k, or `None` where p is
/// outside the model's domain (the step is then rejected).
pub trait Model {
    /// Number of parameters.
    fn n_params(&self) -> usize;
    /// f(x; p) and its gradient with respect to p.
    fn eval(&self, x: f64, p: &[f64], grad: &mut [f64]) -> Option<f64>;
}

/// Solver settings.
#[derive(Debug, Clone, Copy)]
pub struct LmOptions {
    /// Maximum number of Jacobian evaluations (outer iterations).
    pub max_iterations: usize,
    /// Relative parameter change below which an accepted step ends the iteration.
    pub x_tol: f64,
    /// Scaled-gradient bound for accepting a point where no step lowers chi2.
    pub gradient_tol: f64,
    /// Initial damping lambda.
    pub lambda0: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        Self {
            max_iterations: 500,
            x_tol: 1e-10,
            gradient_tol: 1e-6,
            lambda0: 1e-3,
        }
    }
}

/// The outcome of a Levenberg-Marquardt run.
#[derive(Debug, Clone)]
pub struct LmResult {
    /// Parameters at the last accepted point.
    pub params: Vec<f64>,
    /// chi2 = sum w_i r_i^2 at `params`.
    pub chi2: f64,
    /// J^T W J at `params`, row-major n_params x n_params (J_ik = df(x_i)/dp_k).
    pub jtwj: Vec<f64>,
    /// Outer iterations used.
    pub iterations: usize,
    /// Whether a convergence criterion was met.
    pub converged: bool,
    /// Why the iteration stopped, in words.
    pub stop_reason: String,
}

/// chi2, J^T W J and J^T W r at p; `None` if p is outside the model domain.
fn linearise<M: Model>(
    model: &M,
    x: &[f64],
    y: &[f64],
    w: &[f64],
    p: &[f64],
) -> Option<(f64, Vec<f64>, Vec<f64>)> {
    let n = model.n_params();
    let mut grad = vec![0.0; n];
    let mut a = vec![0.0; n * n];
    let mut g = vec![0.0; n];
    let mut chi2 = 0.0;
    for i in 0..x.len() {
        let f = model.eval(x[i], p, &mut grad)?;
        let r = y[i] - f;
        if !r.is_finite() || grad.iter().any(|d| !d.is_finite()) {
            return None;
        }
        chi2 += w[i] * r * r;
        for k in 0..n {
            g[k] += w[i] * grad[k] * r;
            for l in 0..n {
                a[k * n + l] += w[i] * grad[k] * grad[l];
            }
        }
    }
    Some((chi2, a, g))
}

/// chi2 at p, `None` outside the domain.
pub fn chi_squared<M: Model>(model: &M, x: &[f64], y: &[f64], w: &[f64], p: &[f64]) -> Option<f64> {
    let mut grad = vec![0.0; model.n_params()];
    let mut chi2 = 0.0;
    for i in 0..x.len() {
        let r = y[i] - model.eval(x[i], p, &mut grad)?;
        chi2 += w[i] * r * r;
    }
    chi2.is_finite().then_some(chi2)
}

/// Solves the dense n x n system `a z = b` by Gaussian elimination with partial
/// pivoting; `None` if a pivot is zero or not finite.
pub fn solve_dense(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let mut m = a.to_vec();
    let mut z = b.to_vec();
    for c in 0..n {
        let piv = (c..n).max_by(|&i, &j| m[i * n + c].abs().total_cmp(&m[j * n + c].abs()))?;
        if m[piv * n + c] == 0.0 || !m[piv * n + c].is_finite() {
            return None;
        }
        if piv != c {
            for k in 0..n {
                m.swap(c * n + k, piv * n + k);
            }
            z.swap(c, piv);
        }
        for i in c + 1..n {
            let f = m[i * n + c] / m[c * n + c];
            for k in c..n {
                m[i * n + k] -= f * m[c * n + k];
            }
            z[i] -= f * z[c];
        }
    }
    for c in (0..n).rev() {
        let mut s = z[c];
        for k in c + 1..n {
            s -= m[c * n + k] * z[k];
        }
        z[c] = s / m[c * n + c];
    }
    z.iter().all(|v| v.is_finite()).then_some(z)
}

/// Inverse of a dense symmetric positive definite n x n matrix, `None` if singular or
/// if its reciprocal condition estimate (min/max pivot ratio of the elimination on the
/// diagonally rescaled matrix) is below 1e-14.
pub fn invert_spd(a: &[f64], n: usize) -> Option<Vec<f64>> {
    // Rescale to unit diagonal so the conditioning test is independent of units.
    let d: Vec<f64> = (0..n).map(|k| a[k * n + k]).collect();
    if d.iter().any(|&v| !(v.is_finite() && v > 0.0)) {
        return None;
    }
    let s: Vec<f64> = d.iter().map(|v| 1.0 / v.sqrt()).collect();
    let scaled: Vec<f64> = (0..n * n).map(|ij| a[ij] * s[ij / n] * s[ij % n]).collect();
    // Cholesky of the scaled matrix: pivots tell the conditioning.
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut sum = scaled[i * n + j];
            for k in 0..j {
                sum -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if sum.is_nan() || sum <= 1e-14 {
                    return None;
                }
                l[i * n + i] = sum.sqrt();
            } else {
                l[i * n + j] = sum / l[j * n + j];
            }
        }
    }
    let mut inv = vec![0.0; n * n];
    for c in 0..n {
        let e: Vec<f64> = (0..n).map(|k| if k == c { 1.0 } else { 0.0 }).collect();
        let col = solve_dense(&scaled, &e)?;
        for r in 0..n {
            inv[r * n + c] = col[r] * s[r] * s[c];
        }
    }
    Some(inv)
}

/// Runs Levenberg-Marquardt from `start` on points (x_i, y_i) with weights w_i > 0.
pub fn levenberg_marquardt<M: Model>(
    model: &M,
    x: &[f64],
    y: &[f64],
    w: &[f64],
    start: &[f64],
    opts: &LmOptions,
) -> LmResult {
    let n = model.n_params();
    let mut p = start.to_vec();
    let Some((mut chi2, mut a, mut g)) = linearise(model, x, y, w, &p) else {
        return LmResult {
            params: p,
            chi2: f64::NAN,
            jtwj: vec![f64::NAN; n * n],
            iterations: 0,
            converged: false,
            stop_reason: "the starting point is outside the model's domain".into(),
        };
    };
    let mut lambda = opts.lambda0;
    let result = |p: Vec<f64>, chi2, a, it, converged, why: &str| LmResult {
        params: p,
        chi2,
        jtwj: a,
        iterations: it,
        converged,
        stop_reason: why.to_string(),
    };
    for it in 1..=opts.max_iterations {
        if chi2 == 0.0 {
            return result(p, chi2, a, it, true, "exact fit (chi2 = 0)");
        }
        loop {
            let mut damped = a.clone();
            let max_diag = (0..n).map(|k| a[k * n + k]).fold(0.0_f64, f64::max);
            for k in 0..n {
                damped[k * n + k] += lambda * a[k * n + k].max(1e-12 * max_diag);
            }
            let trial = solve_dense(&damped, &g).map(|delta| {
                let q: Vec<f64> = p.iter().zip(&delta).map(|(pk, dk)| pk + dk).collect();
                (delta, q)
            });
            let accepted = trial.and_then(|(delta, q)| {
                let c = chi_squared(model, x, y, w, &q)?;
                (c < chi2).then_some((delta, q))
            });
            match accepted {
                Some((delta, q)) => {
                    lambda = (lambda / 10.0).max(1e-12);
                    let small = delta
                        .iter()
                        .zip(&q)
                        .all(|(dk, qk)| dk.abs() <= opts.x_tol * (qk.abs() + opts.x_tol));
                    p = q;
                    match linearise(model, x, y, w, &p) {
                        Some((c, a1, g1)) => {
                            chi2 = c;
                            a = a1;
                            g = g1;
                        }
                        None => {
                            return result(
                                p,
                                chi2,
                                a,
                                it,
                                false,
                                "model failed at an accepted point",
                            )
                        }
                    }
                    if small {
                        return result(p, chi2, a, it, true, "relative parameter step below x_tol");
                    }
                    break;
                }
                None => {
                    lambda *= 10.0;
                    if lambda > 1e16 {
                        let scaled_gradient_ok = (0..n)
                            .all(|k| (g[k] * p[k]).abs() <= opts.gradient_tol * chi2.max(1e-300));
                        return if scaled_gradient_ok {
                            result(
                                p,
                                chi2,
                                a,
                                it,
                                true,
                                "no further decrease of chi2 (minimum to round-off)",
                            )
                        } else {
                            result(
                                p,
                                chi2,
                                a,
                                it,
                                false,
                                "stuck: no step lowers chi2 but the gradient is not small",
                            )
                        };
                    }
                }
            }
        }
    }
    let it = opts.max_iterations;
    result(p, chi2, a, it, false, "iteration limit reached")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f = p0 exp(p1 x): a textbook separable test with a known optimum.
    struct Exp;
    impl Model for Exp {
        fn n_params(&self) -> usize {
            2
        }
        fn eval(&self, x: f64, p: &[f64], grad: &mut [f64]) -> Option<f64> {
            let e = (p[1] * x).exp();
            grad[0] = e;
            grad[1] = p[0] * x * e;
            Some(p[0] * e)
        }
    }

    #[test]
    fn recovers_exact_parameters_from_noise_free_data() {
        let x: Vec<f64> = (0..10).map(|i| i as f64 * 0.3).collect();
        let y: Vec<f64> = x.iter().map(|&x| 2.5 * (-0.7 * x).exp()).collect();
        let w = vec![1.0; x.len()];
        let r = levenberg_marquardt(&Exp, &x, &y, &w, &[1.0, 0.1], &LmOptions::default());
        assert!(r.converged, "{}", r.stop_reason);
        assert!((r.params[0] - 2.5).abs() < 1e-9 && (r.params[1] + 0.7).abs() < 1e-9);
    }

    #[test]
    fn optimum_has_zero_gradient_and_is_a_minimum() {
        // Noisy data: the gradient J^T W r must vanish at the optimum and nearby
        // points must have larger chi2.
        let x: Vec<f64> = (0..12).map(|i| i as f64 * 0.25).collect();
        let noise = [
            0.03, -0.02, 0.05, -0.04, 0.01, 0.0, -0.03, 0.02, 0.04, -0.01, -0.02, 0.03,
        ];
        let y: Vec<f64> = x
            .iter()
            .zip(noise)
            .map(|(&x, e)| 1.7 * (-0.4 * x).exp() + e)
            .collect();
        let w: Vec<f64> = (0..12).map(|i| 1.0 + 0.1 * i as f64).collect();
        let r = levenberg_marquardt(&Exp, &x, &y, &w, &[1.0, -1.5], &LmOptions::default());
        assert!(r.converged, "{}", r.stop_reason);
        let (c, a, g) = linearise(&Exp, &x, &y, &w, &r.params).unwrap();
        assert!((c - r.chi2).abs() <= 1e-14 * c.max(1.0));
        // The Gauss-Newton step from the optimum must be negligible.
        let newton = solve_dense(&a, &g).unwrap();
        for k in 0..2 {
            assert!(
                newton[k].abs() < 1e-8 * r.params[k].abs(),
                "step {newton:?}"
            );
            for h in [-1e-4, 1e-4] {
                let mut q = r.params.clone();
                q[k] += h;
                assert!(chi_squared(&Exp, &x, &y, &w, &q).unwrap() > c);
            }
        }
    }

    #[test]
    fn dense_solve_and_spd_inverse() {
        let a = [4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0];
        let b = [1.0, 2.0, 3.0];
        let z = solve_dense(&a, &b).unwrap();
        for i in 0..3 {
            let r: f64 = (0..3).map(|k| a[i * 3 + k] * z[k]).sum::<f64>() - b[i];
            assert!(r.abs() < 1e-14);
        }
        let inv = invert_spd(&a, 3).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let e: f64 = (0..3).map(|k| a[i * 3 + k] * inv[k * 3 + j]).sum();
                assert!((e - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        assert!(invert_spd(&[1.0, 1.0, 1.0, 1.0], 2).is_none());
    }
}
