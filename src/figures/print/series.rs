//! What a panel draws: data series and reference lines, and how each is marked.

use plotters::prelude::*;

/// Opacity of a band's shade (three bands on each other stay readable).
pub(super) const BAND_ALPHA: f64 = 0.18;

/// How a [`Series`] is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mark {
    /// Solid line with filled markers.
    Line,
    /// Solid line with open markers, larger than [`Mark::Line`]'s: a curve that may lie on
    /// another stays visible around it.
    LineHollow,
    /// Dashed line with open markers.
    DashedHollow,
    /// Filled markers only.
    Points,
    /// Open markers only.
    Hollow,
    /// A solid line without markers (a reference curve).
    Rule,
    /// A thick solid line without markers (the paper's `q = q_a^0`).
    Thick,
    /// A dashed line without markers (a reference curve).
    DashedRule,
}

/// One data series of a [`super::Panel`].
pub struct Series {
    /// Legend label (empty: not in the legend).
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Symmetric error bars in y, one per point, if any (variation over tissues, fit errors).
    pub errors: Option<Vec<f64>>,
    /// A shaded band `y ± band` around the points, if any (spread over cells or junctions).
    pub band: Option<Vec<f64>>,
    /// Markers as translucent discs of these radii (pixels), one per point, if any: disc areas
    /// that encode a frequency (the Lewis law), keyed by [`super::Key::Disc`] entries.
    pub radii: Option<Vec<f64>>,
    /// How it is drawn.
    pub mark: Mark,
}

impl Series {
    /// A series without bars or band.
    pub fn new(label: impl Into<String>, color: RGBColor, mark: Mark, points: Vec<(f64, f64)>) -> Self {
        Self { label: label.into(), color, points, errors: None, band: None, radii: None, mark }
    }

    /// With error bars.
    pub fn errors(mut self, errors: Vec<f64>) -> Self {
        self.errors = Some(errors);
        self
    }

    /// With a shaded band.
    pub fn band(mut self, band: Vec<f64>) -> Self {
        self.band = Some(band);
        self
    }

    /// Every y the series draws: its points, and the ends of its bars and band (for a panel's
    /// range, so that no band is cut at the top).
    pub fn y_extent(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.points.iter().map(|p| p.1).collect();
        for spread in [&self.errors, &self.band].into_iter().flatten() {
            v.extend(self.points.iter().zip(spread).flat_map(|(p, e)| [p.1 - e, p.1 + e]));
        }
        v
    }

    /// With disc markers of these radii.
    pub fn radii(mut self, radii: Vec<f64>) -> Self {
        self.radii = Some(radii);
        self
    }
}

/// A vertical reference line, in the legend with its label.
pub struct Reference {
    /// Where.
    pub x: f64,
    /// Legend label.
    pub label: String,
    /// Dash and gap lengths in pixels (`(0, 0)`: solid).
    pub dash: (u32, u32),
    /// Colour.
    pub color: RGBColor,
}

impl Reference {
    /// The paper's dashed line at `q_a^0 = 3.72`, the regular hexagon's shape index.
    pub fn hexagon() -> Self {
        Self { x: 3.72, label: "q_a^0 = 3.72 (hexagon)".into(), dash: (6, 4), color: BLACK }
    }

    /// The paper's dotted line at `q_a^0 = 3.81`, the regular pentagon's shape index and the 2D
    /// model's rigidity transition (Bi et al. 2015).
    pub fn pentagon() -> Self {
        Self { x: 3.81, label: "q_a^0 = 3.81 (pentagon)".into(), dash: (2, 3), color: BLACK }
    }

    /// Both of the paper's lines, as every shape-index panel draws them.
    pub fn shape_lines() -> Vec<Self> {
        vec![Self::hexagon(), Self::pentagon()]
    }
}
