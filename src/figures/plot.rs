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
