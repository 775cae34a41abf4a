//! The periodic rectangular simulation box.

use serde::{Deserialize, Serialize};

/// A periodic rectangular box `L_x × L_y` in the plane of the monolayer.
///
/// Points are never wrapped during a run: the tissue's compiled topology stores, for every
/// junction and every ring entry, the box-vector image it needs, so the force kernel does no
/// minimum-image arithmetic. Wrapping happens only on request ([`crate::Tissue::wrap`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeriodicBox {
    /// Box length along x.
    pub lx: f64,
    /// Box length along y.
    pub ly: f64,
}

impl PeriodicBox {
    /// A box of the given side lengths.
    pub fn new(lx: f64, ly: f64) -> Self {
        Self { lx, ly }
    }

    /// The minimum-image representative of a separation vector.
    #[inline]
    pub fn min_image(&self, d: [f64; 2]) -> [f64; 2] {
        [d[0] - self.lx * (d[0] / self.lx).round(), d[1] - self.ly * (d[1] / self.ly).round()]
    }

    /// The integer box image `(n_x, n_y)` closest to the vector `d`.
    #[inline]
    pub fn image_of(&self, d: [f64; 2]) -> [i32; 2] {
        [nearest_image(d[0], self.lx), nearest_image(d[1], self.ly)]
    }

    /// The shift vector of an integer image.
    #[inline]
    pub fn shift(&self, image: [i32; 2]) -> [f64; 2] {
        [f64::from(image[0]) * self.lx, f64::from(image[1]) * self.ly]
    }

    /// Box area `L_x L_y`.
    pub fn area(&self) -> f64 {
        self.lx * self.ly
    }
}

/// `round(d / l)`, with a division-free fast path for `|d| < 1.5 l` (neighbouring points, the
/// only case in the hot topology compiler), where it is decided by comparisons alone.
#[inline]
fn nearest_image(d: f64, l: f64) -> i32 {
    let h = 0.5 * l;
    if d.abs() < 1.5 * l {
        if d > h {
            1
        } else if d < -h {
            -1
        } else {
            0
        }
    } else {
        (d / l).round() as i32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_image_matches_rounding() {
        let l = 3.7;
        for k in -4000..=4000 {
            let d = k as f64 * 0.0031 * l;
            if (d / l - (d / l).trunc()).abs() != 0.5 {
                assert_eq!(nearest_image(d, l), (d / l).round() as i32, "d = {d}");
            }
        }
    }
}
