//! The harmonic fit of the pure-shear protocol: `Δw(ξ) = G (ξ − ξ0)²/2 + w̃` by least squares,
//! with standard errors.

use serde::{Deserialize, Serialize};

/// The largest condition number κ of the fit's design matrix `[1, x, x²]` that
/// [`HarmonicFit::fit`] accepts. The normal equations square it (relative error about κ² ε, ε
/// the machine epsilon): at κ = 10⁴ the coefficients keep about 8 of their 16 digits. The
/// presets' strain grids (13 or 5 strains evenly spread over ξ ∈ [0.97, 1.03]) have κ = 3.39
/// and 3.08, about one digit.
pub const MAX_CONDITION: f64 = 1e4;

/// A set of strains the harmonic fit cannot resolve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer than three distinct strains, or strains so bunched that `[1, x, x²]` is nearly
    /// singular.
    #[error(
        "the strains do not determine a parabola: the condition number of the fit's design matrix is {condition:.3e} \
         (allowed at most {MAX_CONDITION:e}; at least 3 distinct strains spread over the range)"
    )]
    IllConditioned {
        /// The design matrix's condition number (∞ when singular).
        condition: f64,
    },
}

/// The centring scale `s` (the largest |ξ − 1|) of the fit's variable `x = (ξ − 1)/s`.
fn scale(strains: impl Iterator<Item = f64>) -> f64 {
    strains.map(|xi| (xi - 1.0).abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE)
}

/// The condition number `σ_max/σ_min` of the fit's design matrix `[1, x, x²]` (rows per strain,
/// `x = (ξ − 1)/s`), from nalgebra's singular values; ∞ when fewer than 3 strains, singular or
/// not finite.
pub fn condition_number(strains: &[f64]) -> f64 {
    if strains.len() < 3 {
        return f64::INFINITY;
    }
    let s = scale(strains.iter().copied());
    let x = nalgebra::DMatrix::from_fn(strains.len(), 3, |i, j| ((strains[i] - 1.0) / s).powi(j as i32));
    let sv = x.singular_values();
    let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    if lo > 0.0 && lo.is_finite() && hi.is_finite() {
        hi / lo
    } else {
        f64::INFINITY
    }
}

/// The least-squares fit `Δw = G (ξ − ξ0)²/2 + w̃` with standard errors.
///
/// Fitted as `a + b x + c x²` in the centred, scaled variable `x = (ξ − 1)/s` (s the largest
/// |ξ − 1|): a fit in powers of ξ itself is ill-conditioned and loses the small-strain digits.
/// Then `G = 2c/s²`, `ξ0 = 1 − s b/(2c)`, `w̃ = a − b²/(4c)`; their standard errors follow from the
/// parameter covariance `σ² (XᵀX)⁻¹`, `σ² = RSS/(n − 3)`, by the delta method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HarmonicFit {
    /// Modulus G (extensive: the whole tissue's energy).
    pub g: f64,
    /// Optimal strain ξ0.
    pub xi0: f64,
    /// Offset w̃.
    pub w_tilde: f64,
    /// Standard error of G.
    pub se_g: f64,
    /// Standard error of ξ0.
    pub se_xi0: f64,
    /// Standard error of w̃.
    pub se_w_tilde: f64,
    /// Root-mean-square residual of the fit.
    pub rms_residual: f64,
}

impl HarmonicFit {
    /// Fits `(ξ, Δw)` points (with 3 strains the errors are zero), or refuses strains whose
    /// design matrix has a condition number above [`MAX_CONDITION`] (fewer than 3 distinct ξ).
    /// The solve is by the normal equations, which every stored shear result was computed with.
    pub fn fit(points: &[(f64, f64)]) -> Result<Self, FitError> {
        let condition = condition_number(&points.iter().map(|p| p.0).collect::<Vec<_>>());
        if condition > MAX_CONDITION {
            return Err(FitError::IllConditioned { condition });
        }
        let s = scale(points.iter().map(|p| p.0));
        // Normal equations of [1, x, x²].
        let mut m = [[0.0; 3]; 3];
        let mut r = [0.0; 3];
        for &(xi, y) in points {
            let x = (xi - 1.0) / s;
            let v = [1.0, x, x * x];
            for i in 0..3 {
                r[i] += v[i] * y;
                for j in 0..3 {
                    m[i][j] += v[i] * v[j];
                }
            }
        }
        let inv = inverse3(&m);
        let coef: Vec<f64> = (0..3).map(|i| (0..3).map(|j| inv[i][j] * r[j]).sum()).collect();
        let (a, b, c) = (coef[0], coef[1], coef[2]);
        let rss: f64 = points
            .iter()
            .map(|&(xi, y)| {
                let x = (xi - 1.0) / s;
                let d = y - (a + b * x + c * x * x);
                d * d
            })
            .sum();
        let n = points.len() as f64;
        let sigma2 = if n > 3.0 { rss / (n - 3.0) } else { 0.0 };
        let cov = |i: usize, j: usize| sigma2 * inv[i][j];
        // Gradients of (G, ξ0, w̃) with respect to (a, b, c).
        let grads = [
            [0.0, 0.0, 2.0 / (s * s)],
            [0.0, -s / (2.0 * c), s * b / (2.0 * c * c)],
            [1.0, -b / (2.0 * c), b * b / (4.0 * c * c)],
        ];
        let se = |g: &[f64; 3]| {
            let mut v = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    v += g[i] * cov(i, j) * g[j];
                }
            }
            v.max(0.0).sqrt()
        };
        Ok(Self {
            g: 2.0 * c / (s * s),
            xi0: 1.0 - s * b / (2.0 * c),
            w_tilde: a - b * b / (4.0 * c),
            se_g: se(&grads[0]),
            se_xi0: se(&grads[1]),
            se_w_tilde: se(&grads[2]),
            rms_residual: (rss / n).sqrt(),
        })
    }
}

fn inverse3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    // Adjugate over determinant; cofactor (i, j) from the rows and columns other than i, j.
    let others = |k: usize| match k {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    let cofactor = |i: usize, j: usize| {
        let ((r0, r1), (c0, c1)) = (others(i), others(j));
        let minor = m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
        if (i + j).is_multiple_of(2) {
            minor
        } else {
            -minor
        }
    };
    let det = (0..3).map(|j| m[0][j] * cofactor(0, j)).sum::<f64>();
    let mut inv = [[0.0; 3]; 3];
    for (i, row) in inv.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = cofactor(j, i) / det;
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_harmonic_fit_recovers_synthetic_parameters() {
        let (g, xi0, wt) = (37.5, 1.0042, -0.013);
        let pts: Vec<(f64, f64)> = (0..13)
            .map(|k| {
                let xi = 0.97 + 0.005 * k as f64;
                (xi, g * (xi - xi0) * (xi - xi0) / 2.0 + wt)
            })
            .collect();
        let f = HarmonicFit::fit(&pts).unwrap();
        assert!((f.g - g).abs() < 1e-9 * g, "{f:?}");
        assert!((f.xi0 - xi0).abs() < 1e-12, "{f:?}");
        assert!((f.w_tilde - wt).abs() < 1e-12, "{f:?}");
        assert!(f.rms_residual < 1e-13 && f.se_g < 1e-9, "{f:?}");
    }

    #[test]
    fn strains_that_do_not_determine_a_parabola_are_refused() {
        let parabola = |xs: &[f64]| xs.iter().map(|&x| (x, 5.0 * (x - 1.0) * (x - 1.0))).collect::<Vec<_>>();
        for bad in [&[1.0, 1.0, 1.0][..], &[0.98, 1.02, 0.98, 1.02], &[0.99, 1.01], &[0.97, 1.0, 1.0 + 1e-9]] {
            let e = HarmonicFit::fit(&parabola(bad)).unwrap_err();
            let FitError::IllConditioned { condition } = e.clone();
            assert!(condition > MAX_CONDITION, "{bad:?}: {e}");
            assert!(e.to_string().contains("at least 3 distinct strains"), "{e}");
        }
        // The paper's grids: 13 and 5 strains evenly over [0.97, 1.03].
        for n in [13, 5] {
            let xs: Vec<f64> = (0..n).map(|k| 0.97 + 0.06 * k as f64 / (n - 1) as f64).collect();
            let c = condition_number(&xs);
            assert!((3.0..3.4).contains(&c), "{n} strains: condition number {c}");
            assert!((HarmonicFit::fit(&parabola(&xs)).unwrap().g - 10.0).abs() < 1e-9);
        }
    }

    #[test]
    fn fit_errors_grow_with_noise() {
        // Deterministic "noise" ±ε on a parabola: the standard error of G is of order ε/s².
        let pts: Vec<(f64, f64)> = (0..13)
            .map(|k| {
                let xi = 0.97 + 0.005 * k as f64;
                let eps = if k % 2 == 0 { 1e-6 } else { -1e-6 };
                (xi, 10.0 * (xi - 1.0) * (xi - 1.0) / 2.0 + eps)
            })
            .collect();
        let f = HarmonicFit::fit(&pts).unwrap();
        assert!((f.g - 10.0).abs() < 0.05, "{f:?}");
        assert!(f.se_g > 1e-4 && f.se_g < 1e-2, "{f:?}");
        assert!((f.rms_residual - 1e-6).abs() < 2e-7, "{f:?}");
    }
}
