//! Legends: keys drawn as their series are, in a strip of their own below a figure's panels.

use super::series::{Mark, Reference, Series, BAND_ALPHA};
use super::{font, DPI, LABEL_PT};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The line of a legend key: solid, dashed `(on, off)` pixels, or none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// A solid line.
    Solid,
    /// A dashed line.
    Dashed(u32, u32),
    /// No line (markers only).
    None,
    /// A thick solid line.
    Thick,
    /// A filled square with a black border (a colour swatch, no line).
    Swatch,
    /// A translucent disc of this radius in pixels (the size key of disc markers).
    Disc(u32),
}

/// Pixels of a legend key's line.
const KEY_WIDTH: i32 = 20;

/// A legend key at `(x, y)`: a [`KEY_WIDTH`]-pixel line as `key` says and, if any, a marker.
pub(super) fn legend_key<'a, DB: DrawingBackend + 'a>(
    x: i32,
    y: i32,
    color: RGBColor,
    key: Key,
    marker: Option<ShapeStyle>,
) -> impl plotters::element::IntoDynElement<'a, DB, (i32, i32)> {
    banded_key(x, y, color, key, marker, false)
}

/// [`legend_key`] over a shaded band's swatch if `band`.
fn banded_key<'a, DB: DrawingBackend + 'a>(
    x: i32,
    y: i32,
    color: RGBColor,
    key: Key,
    marker: Option<ShapeStyle>,
    band: bool,
) -> impl plotters::element::IntoDynElement<'a, DB, (i32, i32)> {
    // Four segments always (the element's type is fixed); unused ones have no length.
    let mut segments = [(KEY_WIDTH / 2, KEY_WIDTH / 2); 4];
    match key {
        Key::Solid | Key::Thick => segments[0] = (0, KEY_WIDTH),
        Key::Dashed(on, off) => {
            let (mut a, mut k) = (0, 0);
            while a < KEY_WIDTH && k < 4 {
                segments[k] = (a, (a + on as i32).min(KEY_WIDTH));
                a += (on + off) as i32;
                k += 1;
            }
        }
        Key::None | Key::Swatch | Key::Disc(_) => {}
    }
    let width = if key == Key::Thick { 3 } else { 1 };
    let seg = |k: usize| PathElement::new(vec![(segments[k].0, 0), (segments[k].1, 0)], color.stroke_width(width));
    // The band's shade and the swatch: two rectangles always (the type is fixed), empty if unused.
    let (fill, outline) = match (key, band) {
        (Key::Swatch, _) => ((color.filled(), 6), (BLACK.stroke_width(1), 6)),
        (_, true) => ((color.mix(BAND_ALPHA).filled(), 5), (WHITE.mix(0.0).stroke_width(0), 0)),
        _ => ((WHITE.mix(0.0).filled(), 0), (WHITE.mix(0.0).stroke_width(0), 0)),
    };
    let square = |(style, r): (ShapeStyle, i32)| {
        let half = if key == Key::Swatch { r } else { KEY_WIDTH / 2 };
        Rectangle::new([(KEY_WIDTH / 2 - half, -r), (KEY_WIDTH / 2 + half, r)], style)
    };
    let dot = match (marker, key) {
        (_, Key::Disc(r)) => Circle::new((KEY_WIDTH / 2, 0), r as i32, color.mix(0.5).filled()),
        (Some(style), _) => Circle::new((KEY_WIDTH / 2, 0), 3, style),
        (None, _) => Circle::new((KEY_WIDTH / 2, 0), 0, color.mix(0.0).filled()),
    };
    EmptyElement::at((x, y)) + square(fill) + square(outline) + seg(0) + seg(1) + seg(2) + seg(3) + dot
}

/// One entry of a [`legend_strip`].
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The label.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Its line.
    pub key: Key,
    /// Its marker: `Some(true)` filled, `Some(false)` open.
    pub marker: Option<bool>,
    /// Drawn over a shaded band's swatch (the series has a band).
    pub band: bool,
}

impl Entry {
    /// A colour swatch (a tiling's side count).
    pub fn swatch(label: impl Into<String>, color: RGBColor) -> Self {
        Self { label: label.into(), color, key: Key::Swatch, marker: None, band: false }
    }

    /// A line of `key` without a marker.
    pub fn line(label: impl Into<String>, color: RGBColor, key: Key) -> Self {
        Self { label: label.into(), color, key, marker: None, band: false }
    }
}

/// The legend entries of labelled series and references, each label once, in order.
pub fn entries<'a>(series: impl IntoIterator<Item = &'a Series>, references: &[Reference]) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    let all = series.into_iter().filter(|s| !s.label.is_empty()).map(Series::entry);
    for e in all.chain(references.iter().map(Reference::entry)) {
        if !out.iter().any(|o| o.label == e.label) {
            out.push(e);
        }
    }
    out
}

/// A figure's legend in a strip of its own (below the panels, so that it covers no data):
/// entries left to right, wrapped into rows.
pub fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    notes: &[&str],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, _) = area.dim_in_pixel();
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let style = TextStyle::from(("sans-serif", font(LABEL_PT)).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let row = (LABEL_PT / 72.0 * DPI * 1.6) as i32;
    let (mut x, mut y) = (8, if entries.is_empty() { -row / 2 } else { row / 2 });
    for e in entries {
        let width = entry_width(e);
        if x + width > w as i32 && x > 8 {
            x = 8;
            y += row;
        }
        let marker = e.marker.map(|filled| if filled { e.color.filled() } else { e.color.stroke_width(1) });
        area.draw(&banded_key::<DB>(x, y, e.color, e.key, marker, e.band).into_dyn())?;
        area.draw(&Text::new(e.label.clone(), (x + KEY_WIDTH + 6, y), style.clone()))?;
        x += width;
    }
    for line in wrapped(notes, w as f64 / DPI) {
        y += row;
        area.draw(&Text::new(line, (8, y), style.clone()))?;
    }
    Ok(())
}

/// The height in inches a [`legend_strip`] of `entries` and `notes` takes across `width_in`
/// inches (text widths estimated at 0.55 em per character).
pub fn strip_inches(entries: &[Entry], notes: &[&str], width_in: f64) -> f64 {
    let width = (width_in * DPI) as i32;
    let (mut x, mut rows) = (8, 1);
    for e in entries {
        let w = entry_width(e);
        if x + w > width && x > 8 {
            x = 8;
            rows += 1;
        }
        x += w;
    }
    let rows = if entries.is_empty() { 0 } else { rows };
    (rows + wrapped(notes, width_in).len()) as f64 * LABEL_PT / 72.0 * 1.6 + 0.06
}

/// The characters of a text as printed: without the [`super::markup`] marks.
fn printed_chars(text: &str) -> usize {
    text.chars().filter(|c| !matches!(c, '_' | '^' | '{' | '}')).count()
}

/// Pixels an entry takes in a [`legend_strip`]: key, gap, label (0.55 em per character), gap.
fn entry_width(e: &Entry) -> i32 {
    KEY_WIDTH + 6 + (0.55 * LABEL_PT / 72.0 * DPI * printed_chars(&e.label) as f64) as i32 + 16
}

/// Notes broken into lines at spaces to fit `width_in` inches (0.55 em per character).
fn wrapped(notes: &[&str], width_in: f64) -> Vec<String> {
    let fits = ((width_in * DPI - 16.0) / (0.55 * LABEL_PT / 72.0 * DPI)) as usize;
    let mut lines = Vec::new();
    for note in notes {
        let mut line = String::new();
        for word in note.split(' ') {
            if !line.is_empty() && printed_chars(&line) + 1 + printed_chars(word) > fits {
                lines.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        lines.push(line);
    }
    lines
}

impl Series {
    /// Its legend entry.
    pub fn entry(&self) -> Entry {
        let (key, marker) = match self.mark {
            Mark::Line => (Key::Solid, Some(true)),
            Mark::LineHollow => (Key::Solid, Some(false)),
            Mark::DashedHollow => (Key::Dashed(5, 3), Some(false)),
            Mark::Points => (Key::None, Some(true)),
            Mark::Hollow => (Key::None, Some(false)),
            Mark::Rule => (Key::Solid, None),
            Mark::Thick => (Key::Thick, None),
            Mark::DashedRule => (Key::Dashed(4, 3), None),
        };
        Entry { label: self.label.clone(), color: self.color, key, marker, band: self.band.is_some() }
    }
}

impl Reference {
    /// Its legend entry.
    pub fn entry(&self) -> Entry {
        let key = if self.dash.0 == 0 { Key::Solid } else { Key::Dashed(self.dash.0, self.dash.1) };
        Entry { label: self.label.clone(), color: self.color, key, marker: None, band: false }
    }
}
