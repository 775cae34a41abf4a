//! Tiling panels: the cells of one plane of a tissue, coloured by side count (Fig. 1 b, c; S1;
//! S2), self-overlapping polygons outlined.

use super::legend::Entry;
use super::{font, LABEL_PT, LETTER_PT};
use crate::observables::polygon_self_intersects;
use crate::state::Tissue;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// Which plane of the monolayer a tiling panel shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layer {
    /// The apical plane (z = h0).
    Apical,
    /// The basal plane (z = 0).
    Basal,
}

/// Fill colour of a cell with `n` sides (the same in every tiling of the suite).
pub fn side_color(n: usize) -> RGBColor {
    match n {
        0..=3 => RGBColor(120, 60, 160),
        4 => RGBColor(245, 195, 50),
        5 => RGBColor(235, 120, 95),
        6 => RGBColor(232, 232, 232),
        7 => RGBColor(110, 185, 110),
        8 => RGBColor(80, 130, 215),
        _ => RGBColor(40, 50, 125),
    }
}

/// Outline of a self-overlapping polygon.
const OVERLAP: RGBColor = RGBColor(220, 0, 0);

/// The legend of a tiling figure: the side counts of the cells it draws (`≤ 3` and `≥ 9`
/// grouped, as coloured), and the self-overlap outline if any polygon has it.
pub fn side_entries(sides: impl IntoIterator<Item = usize>, overlaps: bool) -> Vec<Entry> {
    let mut seen = [false; 7];
    for n in sides {
        seen[n.clamp(3, 9) - 3] = true;
    }
    let label = |k: usize| match k {
        0 => "n ≤ 3 sides".to_string(),
        6 => "n ≥ 9".to_string(),
        k => format!("n = {}", k + 3),
    };
    let mut v: Vec<Entry> = (0..7).filter(|&k| seen[k]).map(|k| Entry::swatch(label(k), side_color(k + 3))).collect();
    if overlaps {
        v.push(Entry::line("self-overlapping polygon", OVERLAP, super::Key::Thick));
    }
    v
}

/// A tiling panel: the cells of one plane in the window `[0, w] × [0, h]` of the periodic box,
/// coloured by side count, with their periodic images where they cross the window's edge;
/// self-overlapping polygons outlined. `letter` is drawn bold and `title` beside it above the
/// tiling.
pub fn tiling_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    letter: &str,
    title: &str,
    tissue: &Tissue,
    layer: Layer,
    window: (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let bx = tissue.periodic_box();
    let (w, h) = window;
    let top = (LETTER_PT / 72.0 * super::DPI * 1.5) as u32;
    let mut chart = ChartBuilder::on(area).margin(3).margin_top(top).build_cartesian_2d(0.0..w, 0.0..h)?;
    chart.plotting_area().fill(&WHITE)?;
    let (ox, oy) = if layer == Layer::Apical { (0, 1) } else { (2, 3) };
    let mut outlines = Vec::new();
    for c in 0..tissue.n_cells() {
        let pts: Vec<(f64, f64)> = tissue.cell_points(c).map(|p| (p[ox], p[oy])).collect();
        let overlapping = polygon_self_intersects(&pts.iter().map(|p| [p.0, p.1]).collect::<Vec<_>>());
        let n = pts.len() as f64;
        let (cx, cy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
        // Shift the cell's centre into the box, then draw the images that reach the window.
        let (sx, sy) = (-bx.lx * (cx / bx.lx).floor(), -bx.ly * (cy / bx.ly).floor());
        let reach = pts.iter().map(|p| (p.0 - cx).abs().max((p.1 - cy).abs())).fold(0.0, f64::max);
        for i in -1..=1 {
            for j in -1..=1 {
                let (dx, dy) = (sx + i as f64 * bx.lx, sy + j as f64 * bx.ly);
                let (x, y) = (cx + dx, cy + dy);
                if x + reach < 0.0 || x - reach > w || y + reach < 0.0 || y - reach > h {
                    continue;
                }
                let poly: Vec<(f64, f64)> = pts.iter().map(|p| (p.0 + dx, p.1 + dy)).collect();
                chart.draw_series(std::iter::once(Polygon::new(poly.clone(), side_color(pts.len()).filled())))?;
                let mut ring = poly;
                ring.push(ring[0]);
                if overlapping {
                    outlines.push(ring.clone());
                }
                chart.draw_series(std::iter::once(PathElement::new(ring, BLACK.stroke_width(1))))?;
            }
        }
    }
    // Outlines last, over every neighbour.
    for ring in outlines {
        chart.draw_series(std::iter::once(PathElement::new(ring, OVERLAP.stroke_width(2))))?;
    }
    area.draw(&Text::new(letter.to_string(), (2, 2), ("sans-serif", font(LETTER_PT), FontStyle::Bold)))?;
    let offset = 6 + (LETTER_PT / 72.0 * super::DPI * 0.7 * letter.chars().count() as f64) as i32;
    area.draw(&Text::new(title.to_string(), (offset, 4), ("sans-serif", font(LABEL_PT))))?;
    Ok(())
}

/// The window of a tiling panel: the whole box up to 144 cells, else the part of it that holds
/// about 144 cells (the paper shows "a part of the model tissue").
pub fn tiling_window(tissue: &Tissue) -> (f64, f64) {
    let bx = tissue.periodic_box();
    let f = (144.0 / tissue.n_cells() as f64).min(1.0).sqrt();
    (bx.lx * f, bx.ly * f)
}
