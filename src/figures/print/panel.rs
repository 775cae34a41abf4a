//! One panel: its frame, ticks, letter and title, reference lines, series with bands and bars.

use super::legend::legend_key;
use super::series::{Mark, Reference, Series, BAND_ALPHA};
use super::{font, mesh_font, DPI, LABEL_PT, LETTER_PT, TICK_PT};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, KeyPointWeight, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// A panel's frame: its letter, title, axes and legend.
pub struct Panel<'a> {
    /// The panel letter (`a`, `b`, …), drawn bold in the upper-left corner.
    pub letter: &'a str,
    /// A short title after the letter (the parameters the panel is at); empty: none.
    pub title: &'a str,
    /// x-axis label.
    pub x_desc: &'a str,
    /// y-axis label.
    pub y_desc: &'a str,
    /// x range.
    pub x_range: (f64, f64),
    /// y range (with `log_y`, both ends > 0).
    pub y_range: (f64, f64),
    /// A logarithmic x axis.
    pub log_x: bool,
    /// A logarithmic y axis (points ≤ 0 are not drawn).
    pub log_y: bool,
    /// Where the legend goes; `None`: no legend in the panel (the figure's strip holds it).
    pub legend: Option<SeriesLabelPosition>,
}

impl<'a> Panel<'a> {
    /// A panel on linear axes without a legend of its own.
    pub fn new(letter: &'a str, x_desc: &'a str, y_desc: &'a str, x_range: (f64, f64), y_range: (f64, f64)) -> Self {
        Self { letter, title: "", x_desc, y_desc, x_range, y_range, log_x: false, log_y: false, legend: None }
    }

    /// With a title after the letter.
    pub fn title(self, title: &'a str) -> Self {
        Self { title, ..self }
    }

    /// With a logarithmic y axis.
    pub fn log_y(self, log_y: bool) -> Self {
        Self { log_y, ..self }
    }
}

/// Ticks of a linear axis over `lo..hi`: multiples of 1, 2 or 5 times a power of ten, about
/// `target` of them, each the exact decimal (`3.9`, not `3.9000000000000004`), both ends'
/// multiples included when inside the range.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    let span = (hi - lo).abs();
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return vec![lo];
    }
    let raw = span / target.max(1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * p).find(|s| *s >= raw * 0.999).unwrap_or(10.0 * p);
    // A tick on an end counts though the division rounds (0.3 / 0.1 = 2.9999999999999996).
    let (a, b) = ((lo.min(hi) / step - 1e-9).ceil() as i64, (lo.max(hi) / step + 1e-9).floor() as i64);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    (a..=b).map(|k| format!("{:.*}", decimals, k as f64 * step).parse().unwrap_or(k as f64 * step)).collect()
}

/// Whether positive `values` span more than two decades (a log axis shows them; within two
/// decades a linear axis reads better).
pub fn spans_decades(values: impl Iterator<Item = f64>) -> bool {
    let (lo, hi) = positive_range(values);
    lo <= hi && hi > 100.0 * lo
}

fn positive_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)))
}

/// A log axis's range covering the positive values of `values`, padded by a factor on each side.
pub fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = positive_range(values);
    if lo > hi {
        return (0.1, 10.0);
    }
    let pad = (hi / lo).powf(0.05).max(1.5);
    (lo / pad, hi * pad)
}

/// A linear axis with its ticks at given values ([`nice_ticks`]): plotters' own choice can stop
/// one step short of the range's end.
struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    fn new(range: (f64, f64), ticks: Vec<f64>) -> Self {
        Self { inner: (range.0..range.1).into(), ticks }
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }
    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // The bold points are the ticks; plotters asks for light points too (none).
        match hint.weight() {
            KeyPointWeight::Bold => self.ticks.clone(),
            KeyPointWeight::Any => self.ticks.clone(),
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// A linear axis's tick label: the shortest decimal of `v / scale`.
fn linear_label(v: f64, span: f64, scale: f64) -> String {
    let v = if v.abs() < 1e-9 * span { 0.0 } else { v / scale };
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" => "0".into(),
        s => s.replace('-', "−"),
    }
}

/// The power of ten a linear axis's ticks are written in units of: 1 for ticks between 10⁻²
/// and 10⁵, else the power of the largest (the axis description then says `(10⁻⁴)`, and every
/// tick is a short decimal of it: one format per axis).
fn axis_scale(ticks: &[f64]) -> f64 {
    let top = ticks.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if top == 0.0 || (1e-2..1e5).contains(&top) {
        1.0
    } else {
        10f64.powi(top.log10().floor() as i32)
    }
}

/// An axis description with its scale: `Δw_v/w_0 (10⁻⁴)`.
fn scaled_desc(desc: &str, scale: f64) -> String {
    if scale == 1.0 {
        desc.to_string()
    } else {
        format!("{desc} ({})", power_of_ten(scale.log10().round() as i32))
    }
}

/// A log axis's tick label: `10⁻⁴` for powers of ten (other ticks unlabelled, except 2 and 5
/// times a power of ten on an axis of less than two decades).
fn log_label(v: f64, span: f64) -> String {
    let e = v.log10();
    if (e - e.round()).abs() < 1e-6 {
        return power_of_ten(e.round() as i32);
    }
    let mantissa = v / 10f64.powf(e.floor());
    if span < 100.0 && [2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-6) && (1e-3..1e6).contains(&v) {
        return format!("{v}");
    }
    String::new()
}

/// `10ᵏ` with a superscript exponent (`1` and `10` for k = 0, 1).
pub fn power_of_ten(k: i32) -> String {
    match k {
        0 => "1".into(),
        1 => "10".into(),
        _ => {
            let sup = |c: char| match c {
                '-' => '⁻',
                '0' => '⁰',
                '1' => '¹',
                '2' => '²',
                '3' => '³',
                '4' => '⁴',
                '5' => '⁵',
                '6' => '⁶',
                '7' => '⁷',
                '8' => '⁸',
                _ => '⁹',
            };
            format!("10{}", k.to_string().chars().map(sup).collect::<String>())
        }
    }
}

/// A number as the paper prints it: `10⁻⁴`, `2.5·10⁻⁴`, or plain decimals between 0.01 and 10⁴.
pub fn scientific(v: f64) -> String {
    if v == 0.0 || (1e-2..1e4).contains(&v.abs()) {
        return format!("{v}");
    }
    let k = v.abs().log10().floor() as i32;
    let mantissa = v / 10f64.powi(k);
    let sign = if v < 0.0 { "−" } else { "" };
    if (mantissa.abs() - 1.0).abs() < 1e-12 {
        format!("{sign}{}", power_of_ten(k))
    } else {
        format!("{sign}{}·{}", (mantissa.abs() * 1e6).round() / 1e6, power_of_ten(k))
    }
}

/// Draws a panel: frame, ticks, reference lines, bands, series, legend, letter and title.
pub fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    series: &[Series],
    references: &[Reference],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    // The span the tick labels judge by: the range's width, or its ratio on a log axis.
    let span = |(a, b): (f64, f64), log: bool| if log { (b / a).abs() } else { (b - a).abs() };
    let (xs, ys) = (span(p.x_range, p.log_x), span(p.y_range, p.log_y));
    let (w, h) = area.dim_in_pixel();
    // About one tick per 0.45 in across, one per 0.3 in up.
    let (nx, ny) =
        (((w as f64 / DPI) / 0.45).round().max(3.0) as usize, ((h as f64 / DPI) / 0.3).round().max(3.0) as usize);
    let (x, y) = (p.x_range.0..p.x_range.1, p.y_range.0..p.y_range.1);
    let x_ticks = Ticked::new(p.x_range, nice_ticks(p.x_range.0, p.x_range.1, nx));
    let y_ticks = Ticked::new(p.y_range, nice_ticks(p.y_range.0, p.y_range.1, ny));
    let (x_scale, y_scale) = (axis_scale(&x_ticks.ticks), axis_scale(&y_ticks.ticks));
    let x_label = |v: &f64| if p.log_x { log_label(*v, xs) } else { linear_label(*v, xs, x_scale) };
    let y_label = |v: &f64| if p.log_y { log_label(*v, ys) } else { linear_label(*v, ys, y_scale) };
    let x_desc = scaled_desc(p.x_desc, if p.log_x { 1.0 } else { x_scale });
    let y_desc = scaled_desc(p.y_desc, if p.log_y { 1.0 } else { y_scale });
    // Room for the widest y tick label (0.55 em per character) beside the axis description.
    let y_chars = if p.log_y {
        let (a, b) = (p.y_range.0.log10().floor() as i32, p.y_range.1.log10().ceil() as i32);
        (a..=b).map(|k| power_of_ten(k).chars().count()).max().unwrap_or(4)
    } else {
        y_ticks.ticks.iter().map(|v| y_label(v).chars().count()).max().unwrap_or(4)
    };
    let y_area = 28 + (0.55 * TICK_PT / 72.0 * DPI * y_chars as f64).ceil() as u32;
    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(26)
        .margin_right(8)
        .margin_left(4)
        .margin_bottom(2)
        .x_label_area_size(34)
        .y_label_area_size(y_area);
    macro_rules! finish {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(&x_desc)
                .y_desc(&y_desc)
                .x_labels(if p.log_x { 12 } else { nx + 2 })
                .y_labels(if p.log_y { 12 } else { ny + 2 })
                .x_label_formatter(&x_label)
                .y_label_formatter(&y_label)
                .label_style(("sans-serif", mesh_font(TICK_PT)))
                .axis_desc_style(("sans-serif", mesh_font(LABEL_PT)))
                .draw()?;
            draw_series(&mut chart, p, series, references)?;
        }};
    }
    match (p.log_x, p.log_y) {
        (false, false) => finish!(builder.build_cartesian_2d(x_ticks, y_ticks)?),
        (false, true) => finish!(builder.build_cartesian_2d(x_ticks, y.log_scale())?),
        (true, false) => finish!(builder.build_cartesian_2d(x.log_scale(), y_ticks)?),
        (true, true) => finish!(builder.build_cartesian_2d(x.log_scale(), y.log_scale())?),
    }
    let letter = ("sans-serif", font(LETTER_PT), FontStyle::Bold);
    area.draw(&Text::new(p.letter.to_string(), (2, 2), letter))?;
    if !p.title.is_empty() {
        let offset = 4 + (LETTER_PT / 72.0 * DPI * 0.7 * p.letter.chars().count() as f64) as i32;
        area.draw(&Text::new(p.title.to_string(), (offset + 4, 4), ("sans-serif", font(LABEL_PT))))?;
    }
    Ok(())
}

/// The shaded bands of `series`, clipped to the frame (on a log axis at its floor).
fn draw_bands<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    p: &Panel,
    series: &[Series],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let ((x0, x1), (y0, y1)) = (p.x_range, p.y_range);
    for s in series {
        if let Some(band) = &s.band {
            let clip = |y: f64| y.clamp(y0, y1);
            let pts: Vec<(f64, f64, f64)> = s
                .points
                .iter()
                .zip(band)
                .filter(|(q, _)| q.0 >= x0 && q.0 <= x1)
                .map(|(q, b)| (q.0, q.1, *b))
                .collect();
            let mut poly: Vec<(f64, f64)> = pts.iter().map(|&(x, m, b)| (x, clip(m + b))).collect();
            poly.extend(pts.iter().rev().map(|&(x, m, b)| (x, clip(m - b))));
            chart.draw_series(std::iter::once(Polygon::new(poly, s.color.mix(BAND_ALPHA).filled())))?;
        }
    }
    Ok(())
}

/// The reference lines, bands, series and legend of [`draw_panel`] on any pair of axes.
fn draw_series<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    p: &Panel,
    series: &[Series],
    references: &[Reference],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let ((x0, x1), (y0, y1)) = (p.x_range, p.y_range);
    for r in references {
        let (color, dash) = (r.color, r.dash);
        let line = vec![(r.x, y0), (r.x, y1)];
        let s = if dash.0 == 0 {
            chart.draw_series(LineSeries::new(line, color.stroke_width(1)))?
        } else {
            chart.draw_series(DashedLineSeries::new(line, dash.0, dash.1, color.stroke_width(1)))?
        };
        let key = r.entry().key;
        s.label(r.label.as_str()).legend(move |(x, y)| legend_key::<DB>(x, y, color, key, None));
    }
    let inside = |&(x, y): &(f64, f64)| {
        x >= x0 && x <= x1 && y >= y0 && y <= y1 && (!p.log_y || y > 0.0) && (!p.log_x || x > 0.0)
    };
    // Bands first, under every line.
    draw_bands(chart, p, series)?;
    for s in series {
        let color = s.color;
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|q| inside(q)).collect();
        if let Some(err) = &s.errors {
            for (&(x, y), &e) in s.points.iter().zip(err) {
                let (lo, hi) = ((y - e).max(y0), (y + e).min(y1));
                if inside(&(x, y)) && e > 0.0 && (!p.log_y || lo > 0.0) {
                    chart.draw_series(std::iter::once(PathElement::new(vec![(x, lo), (x, hi)], color)))?;
                }
            }
        }
        let filled = matches!(s.mark, Mark::Line | Mark::Points);
        let style = if filled { color.filled() } else { color.stroke_width(1) };
        let radius = if filled { 2 } else { 3 };
        // A line leaves the frame where it crosses it (on linear axes; on a log axis, points it
        // cannot show are dropped), so that a fit running past the data's range is still drawn.
        let runs = if p.log_x || p.log_y { vec![pts.clone()] } else { clipped(&s.points, (x0, x1), (y0, y1)) };
        for run in runs {
            match s.mark {
                Mark::Line | Mark::LineHollow | Mark::Rule => {
                    chart.draw_series(LineSeries::new(run, color.stroke_width(1)))?;
                }
                Mark::Thick => {
                    chart.draw_series(LineSeries::new(run, color.stroke_width(3)))?;
                }
                Mark::DashedHollow => {
                    chart.draw_series(DashedLineSeries::new(run, 5, 3, color.stroke_width(1)))?;
                }
                Mark::DashedRule => {
                    chart.draw_series(DashedLineSeries::new(run, 4, 3, color.stroke_width(1)))?;
                }
                Mark::Points | Mark::Hollow => {}
            }
        }
        if let Some(radii) = &s.radii {
            let discs = s.points.iter().zip(radii).filter(|(q, _)| inside(q));
            chart.draw_series(discs.map(|(&q, &r)| Circle::new(q, r.round() as i32, color.mix(0.5).filled())))?;
        }
        let drawn = if matches!(s.mark, Mark::Rule | Mark::DashedRule | Mark::Thick) || s.radii.is_some() {
            chart.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        } else {
            chart.draw_series(pts.iter().map(|&q| Circle::new(q, radius, style)))?
        };
        if !s.label.is_empty() {
            let e = s.entry();
            let style = e.marker.map(|_| style);
            drawn.label(s.label.as_str()).legend(move |(x, y)| legend_key::<DB>(x, y, color, e.key, style));
        }
    }
    if let Some(pos) = &p.legend {
        chart
            .configure_series_labels()
            .position(pos.clone())
            .margin(4)
            .legend_area_size(22)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.5))
            .label_font(("sans-serif", font(LABEL_PT)))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_reach_both_ends() {
        assert_eq!(nice_ticks(2.95, 4.05, 6), vec![3.0, 3.2, 3.4, 3.6, 3.8, 4.0]);
        assert_eq!(nice_ticks(1.4, 4.1, 6), vec![1.5, 2.0, 2.5, 3.0, 3.5, 4.0]);
        assert_eq!(nice_ticks(-0.05, 0.3, 4), vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(linear_label(-0.05, 0.35, 1.0), "−0.05");
        let ticks = nice_ticks(-1e-4, 2e-4, 6);
        let scale = axis_scale(&ticks);
        assert_eq!(scale, 1e-4);
        let labels: Vec<String> = ticks.iter().map(|&v| linear_label(v, 3e-4, scale)).collect();
        assert_eq!(labels, ["−1", "−0.5", "0", "0.5", "1", "1.5", "2"]);
        assert_eq!(scaled_desc("G_v/w_0", scale), "G_v/w_0 (10⁻⁴)");
    }
}

/// A polyline clipped to the rectangle `x × y` (Liang–Barsky on each segment): the pieces that
/// lie inside, each a run of points, broken where the line leaves the rectangle.
fn clipped(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut open = false;
    for w in points.windows(2) {
        let ((ax, ay), (bx, by)) = (w[0], w[1]);
        let (dx, dy) = (bx - ax, by - ay);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut keep = true;
        for (p, q) in [(-dx, ax - x.0), (dx, x.1 - ax), (-dy, ay - y.0), (dy, y.1 - ay)] {
            if p == 0.0 {
                keep &= q >= 0.0;
            } else if p < 0.0 {
                t0 = t0.max(q / p);
            } else {
                t1 = t1.min(q / p);
            }
        }
        if !keep || t0 > t1 {
            open = false;
            continue;
        }
        let (start, end) = ((ax + t0 * dx, ay + t0 * dy), (ax + t1 * dx, ay + t1 * dy));
        if !(open && t0 == 0.0) {
            runs.push(vec![start]);
        }
        runs.last_mut().expect("a run was opened").push(end);
        open = t1 == 1.0;
    }
    runs
}

#[cfg(test)]
mod clip_tests {
    use super::clipped;

    /// A line crossing the frame is cut at its edges; one inside is kept whole; one outside gone.
    #[test]
    fn lines_are_cut_where_they_leave_the_frame() {
        let frame = ((0.0, 10.0), (0.0, 1.0));
        let cut = clipped(&[(0.0, 1.5), (10.0, -0.5)], frame.0, frame.1);
        assert_eq!(cut.len(), 1);
        let [(x0, y0), (x1, y1)] = [cut[0][0], cut[0][1]];
        assert!((x0 - 2.5).abs() < 1e-12 && (y0 - 1.0).abs() < 1e-12, "{x0} {y0}");
        assert!((x1 - 7.5).abs() < 1e-12 && y1.abs() < 1e-12, "{x1} {y1}");
        let whole = clipped(&[(1.0, 0.5), (2.0, 0.6), (3.0, 0.4)], frame.0, frame.1);
        assert_eq!(whole, vec![vec![(1.0, 0.5), (2.0, 0.6), (3.0, 0.4)]]);
        assert!(clipped(&[(1.0, 2.0), (2.0, 3.0)], frame.0, frame.1).is_empty());
        // Out and back in: two runs.
        let two = clipped(&[(1.0, 0.5), (2.0, 1.5), (3.0, 0.5)], frame.0, frame.1);
        assert_eq!(two.len(), 2);
    }
}
