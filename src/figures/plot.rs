//! Shared plotting: panels generic over the backend, paper conventions for reference lines.

use plotters::coord::Shift;
use plotters::prelude::*;

/// Colour of apical quantities.
pub const APICAL: RGBColor = RGBColor(200, 60, 40);
/// Colour of basal quantities.
pub const BASAL: RGBColor = RGBColor(40, 90, 200);

/// One curve: mean ± sd at each x.
pub struct Band<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Colour.
    pub color: RGBColor,
    /// `(x, mean, sd)`, sorted by x.
    pub points: Vec<(f64, f64, f64)>,
}

/// A shape-index panel in the style of Fig. 1 d–g: bands, dashed line at 3.72, dotted at 3.81,
/// thick black `q = q_a0`.
pub fn shape_index_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x_range: (f64, f64),
    y_range: (f64, f64),
    bands: &[Band],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(56)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("target shape index qₐ⁰")
        .y_desc("mean shape index")
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()?;
    let (y0, y1) = y_range;
    chart.draw_series(DashedLineSeries::new(vec![(3.72, y0), (3.72, y1)], 8, 5, BLACK.stroke_width(1)))?;
    chart.draw_series(DashedLineSeries::new(vec![(3.81, y0), (3.81, y1)], 2, 4, BLACK.stroke_width(1)))?;
    let (lo, hi) = (x_range.0.max(y0), x_range.1.min(y1));
    chart
        .draw_series(LineSeries::new(vec![(lo, lo), (hi, hi)], BLACK.stroke_width(3)))?
        .label("q = qₐ⁰")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(3)));
    for b in bands {
        let mut poly: Vec<(f64, f64)> = b.points.iter().map(|&(x, m, s)| (x, m + s)).collect();
        poly.extend(b.points.iter().rev().map(|&(x, m, s)| (x, m - s)));
        chart.draw_series(std::iter::once(Polygon::new(poly, b.color.mix(0.25).filled())))?;
        let color = b.color;
        chart
            .draw_series(LineSeries::new(b.points.iter().map(|&(x, m, _)| (x, m)), color.stroke_width(2)))?
            .label(b.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(b.points.iter().map(|&(x, m, _)| Circle::new((x, m), 3, color.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()?;
    Ok(())
}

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

/// A tiling panel (Fig. 1 b, c; S1; S2): the cells of one plane in the window
/// `[0, w] × [0, h]` of the periodic box, coloured by side count, with their periodic images
/// where they cross the window's edge.
pub fn tiling_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    tissue: &crate::state::Tissue,
    layer: Layer,
    window: (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let bx = tissue.periodic_box();
    let (w, h) = window;
    let mut chart =
        ChartBuilder::on(area).caption(title, ("sans-serif", 18)).margin(6).build_cartesian_2d(0.0..w, 0.0..h)?;
    chart.plotting_area().fill(&WHITE)?;
    let (ox, oy) = if layer == Layer::Apical { (0, 1) } else { (2, 3) };
    for c in 0..tissue.n_cells() {
        let pts: Vec<(f64, f64)> = tissue.cell_points(c).map(|p| (p[ox], p[oy])).collect();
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
                chart.draw_series(std::iter::once(PathElement::new(ring, BLACK.stroke_width(1))))?;
            }
        }
    }
    Ok(())
}

/// The window of a tiling panel: the whole box up to 144 cells, else the part of it that holds
/// about 144 cells (the paper shows "a part of the model tissue").
pub fn tiling_window(tissue: &crate::state::Tissue) -> (f64, f64) {
    let bx = tissue.periodic_box();
    let f = (144.0 / tissue.n_cells() as f64).min(1.0).sqrt();
    (bx.lx * f, bx.ly * f)
}

/// A legend strip of the side-count colours, `n = 4 … 9+`.
pub fn side_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = area.dim_in_pixel();
    let labels = ["≤3", "4", "5", "6", "7", "8", "≥9"];
    let step = w as i32 / (labels.len() as i32 + 1);
    area.draw(&Text::new("sides:", (8, h as i32 / 2 - 8), ("sans-serif", 16)))?;
    for (k, l) in labels.iter().enumerate() {
        let x = step * (k as i32 + 1);
        let n = if k == 0 { 3 } else { k + 3 };
        area.draw(&Rectangle::new([(x, h as i32 / 2 - 9), (x + 18, h as i32 / 2 + 9)], side_color(n).filled()))?;
        area.draw(&Rectangle::new([(x, h as i32 / 2 - 9), (x + 18, h as i32 / 2 + 9)], BLACK))?;
        area.draw(&Text::new(*l, (x + 24, h as i32 / 2 - 8), ("sans-serif", 16)))?;
    }
    Ok(())
}

/// One curve of an [`xy_panel`].
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: Style,
}

/// How a [`Curve`] is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Solid line with markers.
    Line,
    /// Dashed line, no markers.
    Dashed,
    /// Markers only (scatter).
    Points,
    /// Open markers only (a second scatter over [`Style::Points`]).
    Hollow,
}

/// Axes of an [`xy_panel`].
pub struct Axes<'a> {
    /// Panel title.
    pub title: &'a str,
    /// x-axis label.
    pub x_desc: &'a str,
    /// y-axis label.
    pub y_desc: &'a str,
    /// x range.
    pub x_range: (f64, f64),
    /// y range (with `log_y`, both ends > 0).
    pub y_range: (f64, f64),
    /// Draw the reference lines at q_a0 = 3.72 (dashed) and 3.81 (dotted).
    pub reference_lines: bool,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
    /// A logarithmic y axis, for values that span decades (points ≤ 0 are not drawn).
    pub log_y: bool,
}

/// Colour of the matched 2D APE model beside the 3D model's heights.
pub const MODEL_2D: RGBColor = RGBColor(120, 50, 160);

/// A tick label without spurious digits: `14000`, `0.05`, `3.9`; far from 1, `1e-8`.
pub fn tick(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
        // Four significant digits, trailing zeros dropped: 9.9999999e-5 reads 1e-4.
        let e = format!("{v:.3e}");
        let (mantissa, exponent) = e.split_once('e').unwrap_or((&e, "0"));
        let mantissa =
            if mantissa.contains('.') { mantissa.trim_end_matches('0').trim_end_matches('.') } else { mantissa };
        return format!("{mantissa}e{exponent}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Whether positive `values` span more than two decades (a log axis shows them; within two
/// decades a linear axis reads better, and plotters labels too few or too many log ticks).
pub fn spans_decades(values: impl Iterator<Item = f64>) -> bool {
    let (lo, hi) = log_range_raw(values);
    lo <= hi && hi > 100.0 * lo
}

fn log_range_raw(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)))
}

/// A log axis's range covering the positive values of `values`, padded by a factor on each side.
pub fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = log_range_raw(values);
    if lo > hi {
        return (0.1, 10.0);
    }
    let pad = (hi / lo).powf(0.05).max(1.5);
    (lo / pad, hi * pad)
}

/// A panel of curves with markers; a curve's legend entry is drawn as the curve is (line and
/// marker, dashes, or marker).
pub fn xy_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    axes: &Axes,
    curves: &[Curve],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let Axes { title, x_desc, y_desc, x_range, y_range, .. } = *axes;
    let mut builder = ChartBuilder::on(area);
    builder.caption(title, ("sans-serif", 20)).margin(12).x_label_area_size(46).y_label_area_size(70);
    let x_span = (x_range.1 - x_range.0).abs();
    let x_tick = move |v: &f64| tick(if v.abs() < 1e-9 * x_span { 0.0 } else { *v });
    // The same mesh on either kind of y axis (their chart types differ).
    macro_rules! mesh {
        ($chart:expr, $y_tick:expr) => {
            $chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(x_desc)
                .y_desc(y_desc)
                .x_label_formatter(&x_tick)
                .y_label_formatter($y_tick)
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 17))
                .draw()?
        };
    }
    if axes.log_y {
        let mut chart = builder.build_cartesian_2d(x_range.0..x_range.1, (y_range.0..y_range.1).log_scale())?;
        mesh!(chart, &|v: &f64| tick(*v));
        draw_curves(&mut chart, axes, curves)
    } else {
        let mut chart = builder.build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)?;
        // A tick meant to be 0 arrives as rounding noise (−2.2e-16): snap it.
        let span = (y_range.1 - y_range.0).abs();
        mesh!(chart, &move |v: &f64| tick(if v.abs() < 1e-9 * span { 0.0 } else { *v }));
        draw_curves(&mut chart, axes, curves)
    }
}

/// The reference lines, curves and legend of an [`xy_panel`], on a linear or a log y axis.
fn draw_curves<'a, DB: DrawingBackend + 'a, Y: plotters::coord::ranged1d::Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    axes: &Axes,
    curves: &[Curve],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (x_range, (y0, y1)) = (axes.x_range, axes.y_range);
    if axes.reference_lines {
        chart.draw_series(DashedLineSeries::new(vec![(3.72, y0), (3.72, y1)], 8, 5, BLACK.stroke_width(1)))?;
        chart.draw_series(DashedLineSeries::new(vec![(3.81, y0), (3.81, y1)], 2, 4, BLACK.stroke_width(1)))?;
    }
    let inside = |&(x, y): &(f64, f64)| x >= x_range.0 && x <= x_range.1 && y >= y0 && y <= y1;
    // On a log axis a point ≤ 0 has no place: such points are left out (a line breaks there).
    let drawable =
        |c: &Curve| -> Vec<(f64, f64)> { c.points.iter().copied().filter(|p| !axes.log_y || p.1 > 0.0).collect() };
    for c in curves {
        let (color, points) = (c.color, drawable(c));
        let labelled = !c.label.is_empty();
        match c.style {
            Style::Points => {
                let s = chart
                    .draw_series(points.iter().filter(|p| inside(p)).map(|&p| Circle::new(p, 4, color.filled())))?;
                if labelled {
                    s.label(c.label.as_str()).legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
                }
            }
            Style::Hollow => {
                let open = color.stroke_width(2);
                let s = chart.draw_series(points.iter().filter(|p| inside(p)).map(|&p| Circle::new(p, 7, open)))?;
                if labelled {
                    s.label(c.label.as_str()).legend(move |(x, y)| Circle::new((x + 10, y), 7, open));
                }
            }
            Style::Dashed => {
                let s = chart.draw_series(DashedLineSeries::new(points, 6, 4, color.stroke_width(2)))?;
                if labelled {
                    s.label(c.label.as_str()).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (6, 0)], color.stroke_width(2))
                            + PathElement::new(vec![(10, 0), (16, 0)], color.stroke_width(2))
                            + PathElement::new(vec![(20, 0), (24, 0)], color.stroke_width(2))
                    });
                }
            }
            Style::Line => {
                let s = chart.draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?;
                if labelled {
                    s.label(c.label.as_str()).legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (24, 0)], color.stroke_width(2))
                            + Circle::new((12, 0), 3, color.filled())
                    });
                }
                chart.draw_series(points.iter().filter(|p| inside(p)).map(|&p| Circle::new(p, 3, color.filled())))?;
            }
        }
    }
    if curves.iter().any(|c| !c.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(axes.legend.clone())
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()?;
    }
    Ok(())
}

/// One side of a Lewis-law panel: `(n, count, mean A/Ā, sd)` and the fitted slope.
pub struct LewisSeries {
    /// Legend label.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// `(n, count, mean, sd)` per side count.
    pub points: Vec<(usize, usize, f64, f64)>,
    /// Fitted slope `1/(6 − n0)`; the fit line is `1 + s (n − 6)`.
    pub slope: f64,
}

/// A Lewis-law panel (Fig. 2, S5 a): mean relative area vs side count with standard-deviation
/// bars, disc areas proportional to the frequency of n, and the fit line.
pub fn lewis_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    series: &[LewisSeries],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let ns = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (nmin, nmax) = ns.fold((usize::MAX, 0), |(a, b), n| (a.min(n), b.max(n)));
    let ys = series.iter().flat_map(|s| s.points.iter().flat_map(|p| [p.2 - p.3, p.2 + p.3]));
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
    let total: usize = series.first().map_or(1, |s| s.points.iter().map(|p| p.1).sum());
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d(nmin as f64 - 0.6..nmax as f64 + 0.6, (lo - 0.05).min(0.6)..(hi + 0.05).max(1.4))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("number of sides n")
        .y_desc("mean area A(n)/Ā")
        .x_labels(nmax - nmin + 3)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()?;
    for (k, s) in series.iter().enumerate() {
        let color = s.color;
        // Offset the two sides a little so their bars do not overlap.
        let off = (k as f64 - 0.5 * (series.len() as f64 - 1.0)) * 0.12;
        let (a, b) = (nmin as f64 - 0.5, nmax as f64 + 0.5);
        chart
            .draw_series(LineSeries::new([a, b].map(|n| (n, 1.0 + s.slope * (n - 6.0))), color.stroke_width(2)))?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        for &(n, count, m, sd) in &s.points {
            let x = n as f64 + off;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, m - sd), (x, m + sd)],
                color.stroke_width(1),
            )))?;
            let r = (32.0 * (count as f64 / total as f64).sqrt()).max(2.0) as i32;
            chart.draw_series(std::iter::once(Circle::new((x, m), r, color.mix(0.55).filled())))?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    /// Tick labels carry no spurious digits.
    #[test]
    fn tick_labels_are_short() {
        for (v, want) in [
            (14000.0, "14000"),
            (0.05, "0.05"),
            (3.9000000000000004, "3.9"),
            (-0.0, "0"),
            (9.99999999999e-5, "1e-4"),
            (2.5e-8, "2.5e-8"),
            (1e6, "1e6"),
        ] {
            assert_eq!(super::tick(v), want, "{v}");
        }
    }
}
