//! Statistics over independent replicates (seeds), the small fits the claims use, and the
//! seed-paired errors of the cost studies.
//!
//! A single disordered tissue is one draw: its mean shape index, shear modulus or Lewis-law
//! slope differs from another seed's tissue by an amount that no longer run removes. Statements
//! about the model are therefore made on seed ensembles: the ensemble mean, the seed-to-seed
//! standard deviation (with n − 1), and the standard error of the mean. A comparison of two
//! quantities measured on the same tissues (3D and 2D energy, q_a and q_b, two heights of one
//! initial tissue) is *seed-paired*: its noise is that of the per-seed differences, which is
//! smaller than that of either quantity when both follow the tissue.

use serde::Serialize;

/// Mean, seed-to-seed standard deviation and standard error of one observable over seeds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SeedStats {
    /// The value on each seed, in seed order.
    pub values: Vec<f64>,
    /// Their mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1); 0 for a single value.
    pub sd: f64,
    /// Standard error of the mean, `sd / √n`.
    pub se: f64,
}

impl SeedStats {
    /// The statistics of `values` (one per seed; summed in the given order).
    pub fn of(values: Vec<f64>) -> Self {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let ss: f64 = values.iter().map(|x| (x - mean) * (x - mean)).sum();
        let sd = if values.len() > 1 { (ss / (n - 1.0)).sqrt() } else { 0.0 };
        Self { mean, sd, se: sd / n.sqrt(), values }
    }

    /// The smallest value (+∞ for none).
    pub fn min(&self) -> f64 {
        self.values.iter().cloned().fold(f64::INFINITY, f64::min)
    }

    /// The largest value (−∞ for none).
    pub fn max(&self) -> f64 {
        self.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The seed-paired differences `a − b` (the same seeds in the same order).
    pub fn paired(a: &[f64], b: &[f64]) -> Self {
        assert_eq!(a.len(), b.len(), "paired statistics need the same seeds");
        Self::of(a.iter().zip(b).map(|(x, y)| x - y).collect())
    }
}

/// `(max − min) / mean` of `v`.
pub fn relative_spread(v: &[f64]) -> f64 {
    spread(v) / (v.iter().sum::<f64>() / v.len() as f64)
}

/// `max − min` of `v`.
pub fn spread(v: &[f64]) -> f64 {
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
    hi - lo
}

/// A least-squares line `y = a + b x`: the slope `b` and its standard error.
pub fn line_fit(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let b = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
    let rss: f64 = pts.iter().map(|p| (p.1 - my - b * (p.0 - mx)).powi(2)).sum();
    (b, (rss / (n - 2.0).max(1.0) / sxx).sqrt())
}

/// Where a curve sampled at increasing `x` first changes sign from negative to non-negative,
/// by linear interpolation between the two samples around the change; `None` if it never does.
pub fn first_upward_crossing(pts: &[(f64, f64)]) -> Option<f64> {
    pts.windows(2).find(|w| w[0].1 < 0.0 && w[1].1 >= 0.0).map(|w| {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        x0 + (x1 - x0) * (-y0) / (y1 - y0)
    })
}

/// The number of sign changes of a sampled curve (zeros count with the preceding sign).
pub fn sign_changes(ys: &[f64]) -> usize {
    let signs: Vec<bool> = ys.iter().map(|&y| y >= 0.0).collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

/// Error and noise of one observable against a reference, from `(point, reference)` values per
/// scene, paired by seed: per scene the mean of the paired differences and its standard error;
/// then the RMS of each over the scenes where every value is defined (NaN if there is none).
pub fn paired_error<'a>(scenes: impl Iterator<Item = (&'a [f64], &'a [f64])>) -> (f64, f64) {
    let (mut e2, mut n2, mut defined) = (0.0, 0.0, 0usize);
    for (a, b) in scenes {
        if !a.iter().chain(b).all(|x| x.is_finite()) {
            continue;
        }
        defined += 1;
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        let n = d.len() as f64;
        let mean = d.iter().sum::<f64>() / n;
        let se =
            if d.len() > 1 { (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt() } else { 0.0 };
        e2 += mean * mean;
        n2 += se * se;
    }
    if defined == 0 {
        return (f64::NAN, f64::NAN);
    }
    let n = defined as f64;
    ((e2 / n).sqrt(), (n2 / n).sqrt())
}

/// [`paired_error`] of every observable: `values` and `reference` are `[scene][observable][seed]`
/// (the same scenes and seeds in the same order); returns the error and the noise per observable.
pub fn paired_errors<const N: usize>(values: &[[Vec<f64>; N]], reference: &[[Vec<f64>; N]]) -> ([f64; N], [f64; N]) {
    let (mut error, mut noise) = ([0.0; N], [0.0; N]);
    for k in 0..N {
        (error[k], noise[k]) =
            paired_error(values.iter().zip(reference).map(|(a, b)| (a[k].as_slice(), b[k].as_slice())));
    }
    (error, noise)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_statistics_use_the_sample_deviation() {
        let s = SeedStats::of(vec![1.0, 2.0, 3.0]);
        assert_eq!((s.mean, s.sd), (2.0, 1.0));
        assert!((s.se - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        let p = SeedStats::paired(&[3.0, 5.0], &[1.0, 2.0]);
        assert_eq!(p.values, vec![2.0, 3.0]);
        assert_eq!(SeedStats::of(vec![4.0]).sd, 0.0);
    }

    #[test]
    fn crossings_interpolate_and_count() {
        let pts = [(1.0, -2.0), (2.0, -1.0), (3.0, 1.0), (4.0, 2.0)];
        assert_eq!(first_upward_crossing(&pts), Some(2.5));
        assert_eq!(first_upward_crossing(&[(1.0, 1.0), (2.0, 2.0)]), None);
        assert_eq!(sign_changes(&[-1.0, 1.0, -1.0, 0.0]), 3);
        assert_eq!(sign_changes(&[1.0, 2.0]), 0);
    }

    #[test]
    fn the_line_fit_recovers_a_line() {
        let (b, se) = line_fit(&[(0.0, 1.0), (1.0, 3.0), (2.0, 5.0)]);
        assert!((b - 2.0).abs() < 1e-14 && se < 1e-14);
    }
}
