//! Figures at print size: a canvas of a journal's width in inches, fonts in points at that
//! size, bold panel letters in the corner, the paper's notation, every reference line in the
//! legend, and the legend in a strip of its own below the panels, where it covers no data.
//!
//! The SVG's user unit is 1/[`DPI`] inch and the document carries its physical size
//! ([`physical_size`]), so a 7-inch figure prints at 7 inches with its fonts at the stated
//! points. plotters writes a requested font size `s` as `s / 1.24` in the SVG; [`font`] asks for
//! the size that comes out at the points wanted.
//!
//! Text is written in the paper's notation with `_` and `^` for sub- and superscripts
//! (`q_a^0`, `q_b`, `G_p/w_0`, `w_{3D}`), which [`markup`] turns into SVG `tspan`s at
//! [`SCRIPT_PT`]. How uncertainty is drawn, the same in every figure: the spread over the cells
//! or junctions of one tissue is a shaded band (mean ± sd), the variation over tissues (seeds)
//! and a fit's standard error are error bars.
//!
//! A figure is a [`Sheet`]: its width, the height of its panels, their grid, its legend and
//! notes; [`Sheet::render`] draws the panels through a closure and returns the finished SVG.

mod legend;
mod panel;
mod series;
mod tiling;

pub use legend::{entries, legend_strip, strip_inches, Entry, Key};
pub use panel::{draw_panel, log_range, nice_ticks, power_of_ten, scientific, spans_decades, Panel};
pub use series::{Mark, Reference, Series};
pub use tiling::{side_color, side_entries, tiling_panel, tiling_window, Layer};

use plotters::coord::Shift;
use plotters::prelude::*;

/// SVG user units per inch.
pub const DPI: f64 = 100.0;

/// A journal's two-column width (inches).
pub const TWO_COLUMNS: f64 = 7.0;

/// A journal's one-column width (inches).
pub const ONE_COLUMN: f64 = 3.4;

/// Font sizes in points at print size: tick labels.
pub const TICK_PT: f64 = 7.5;
/// Axis labels, panel titles and legends.
pub const LABEL_PT: f64 = 8.0;
/// Panel letters (bold).
pub const LETTER_PT: f64 = 10.0;
/// Sub- and superscripts ([`markup`]): smaller than the text they sit in, and no smaller than
/// the 7 pt a journal prints.
pub const SCRIPT_PT: f64 = 7.0;

/// Colour of apical quantities.
pub const APICAL: RGBColor = RGBColor(200, 60, 40);
/// Colour of basal quantities.
pub const BASAL: RGBColor = RGBColor(40, 90, 200);
/// Colour of the matched 2D APE model.
pub const MODEL_2D: RGBColor = RGBColor(120, 50, 160);

/// The size to ask plotters for so that the SVG's text is `points` high at print size.
pub fn font(points: f64) -> f64 {
    points / 72.0 * DPI * 1.24
}

/// [`font`] for a chart's tick labels and axis descriptions, which plotters rounds down to a
/// whole size first: the next whole size up, so that the text is at least `points` high.
fn mesh_font(points: f64) -> f64 {
    font(points).ceil()
}

/// Canvas pixels for a size in inches.
pub fn pixels(width_in: f64, height_in: f64) -> (u32, u32) {
    ((width_in * DPI).round() as u32, (height_in * DPI).round() as u32)
}

/// The SVG with its physical size: `width="Win" height="Hin"` over the same view box.
pub fn physical_size(svg: String, width_in: f64, height_in: f64) -> String {
    let (w, h) = pixels(width_in, height_in);
    let old = format!("<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\"");
    let new = format!("<svg width=\"{width_in}in\" height=\"{height_in}in\" viewBox=\"0 0 {w} {h}\"");
    svg.replacen(&old, &new, 1)
}

/// A finished figure: [`physical_size`], then [`markup`].
pub fn finish(svg: String, width_in: f64, height_in: f64) -> String {
    markup(&physical_size(svg, width_in, height_in))
}

/// The text of every `<text>` element with `_x`, `_{xy}`, `^x`, `^{xy}` written as sub- and
/// superscript `tspan`s at [`SCRIPT_PT`] (an escaped `\_` or `\^` stays a literal character).
pub fn markup(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len() + svg.len() / 8);
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let Some(open_end) = rest[start..].find('>').map(|k| start + k + 1) else { break };
        let Some(close) = rest[open_end..].find("</text>").map(|k| open_end + k) else { break };
        out.push_str(&rest[..open_end]);
        out.push_str(&scripts(&rest[open_end..close]));
        rest = &rest[close..];
    }
    out.push_str(rest);
    out
}

/// [`markup`] of one text's content.
fn scripts(text: &str) -> String {
    // Rounded up, so that the written size is not below SCRIPT_PT.
    let size = (SCRIPT_PT / 72.0 * DPI * 1000.0).ceil() / 1000.0;
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if matches!(chars.peek(), Some('_' | '^')) => out.extend(chars.next()),
            '_' | '^' if chars.peek().is_some() => {
                let shift = if c == '_' { "sub" } else { "super" };
                let script: String = if chars.peek() == Some(&'{') {
                    chars.next();
                    chars.by_ref().take_while(|&c| c != '}').collect()
                } else {
                    chars.next().into_iter().collect()
                };
                out.push_str(&format!("<tspan baseline-shift=\"{shift}\" font-size=\"{size:.3}\">{script}</tspan>"));
            }
            c => out.push(c),
        }
    }
    out
}

/// A figure: its width, the height of its grid of panels, and the legend strip below them.
pub struct Sheet {
    /// Width (inches): [`TWO_COLUMNS`] or [`ONE_COLUMN`].
    pub width_in: f64,
    /// Height of the panels (inches), the legend strip not counted.
    pub panels_in: f64,
    /// Rows and columns of panels.
    pub grid: (usize, usize),
    /// The legend's entries.
    pub legend: Vec<Entry>,
    /// Lines of text under the legend (what the bands and bars are, what is left out).
    pub notes: Vec<String>,
}

/// A drawing area of a [`Sheet`].
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

impl Sheet {
    /// The finished SVG: `draw` gets the panel areas row by row and draws them.
    pub fn render(&self, draw: impl FnOnce(&[Area]) -> anyhow::Result<()>) -> anyhow::Result<String> {
        let notes: Vec<&str> = self.notes.iter().map(String::as_str).collect();
        let strip = if self.legend.is_empty() && notes.is_empty() {
            0.0
        } else {
            strip_inches(&self.legend, &notes, self.width_in)
        };
        // Whole pixels, so that the physical size is the view box's.
        let height = ((self.panels_in + strip) * DPI).round() / DPI;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, pixels(self.width_in, height)).into_drawing_area();
            root.fill(&WHITE).map_err(super::plot_error)?;
            let (top, bottom) = root.split_vertically(pixels(self.width_in, self.panels_in).1);
            draw(&top.split_evenly(self.grid))?;
            if strip > 0.0 {
                legend_strip(&bottom, &self.legend, &notes).map_err(super::plot_error)?;
            }
            root.present().map_err(super::plot_error)?;
        }
        Ok(finish(svg, self.width_in, height))
    }
}

/// The panel areas of a figure and the area of its legend strip.
pub type Layout<DB> = (Vec<DrawingArea<DB, Shift>>, DrawingArea<DB, Shift>);

/// A figure of `panels` side by side above a legend strip of `strip_in` inches: the root
/// (filled white), the panel areas and the strip's area.
pub fn layout<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: usize,
    strip_in: f64,
) -> Result<Layout<DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (_, h) = root.dim_in_pixel();
    let (top, strip) = root.split_vertically(h - (strip_in * DPI).round() as u32);
    Ok((top.split_evenly((1, panels)), strip))
}

/// A figure of `n` panels side by side, `panels_in` high across `width_in`, above the legend
/// strip of `legend` and `notes`: `draw` gets the panel areas and draws them.
pub fn row_figure(
    width_in: f64,
    panels_in: f64,
    n: usize,
    legend: &[Entry],
    notes: &[&str],
    draw: impl FnOnce(&[Area]) -> anyhow::Result<()>,
) -> anyhow::Result<String> {
    let strip = strip_inches(legend, notes, width_in);
    let height = panels_in + strip;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, pixels(width_in, height)).into_drawing_area();
        let (panels, strip) = layout(&root, n, strip).map_err(super::plot_error)?;
        draw(&panels)?;
        legend_strip(&strip, legend, notes).map_err(super::plot_error)?;
        root.present().map_err(super::plot_error)?;
    }
    Ok(finish(svg, width_in, height))
}

/// Every `font-size` in an SVG, in points at its physical width (`None` if the document states
/// no physical width in inches).
pub fn font_sizes_pt(svg: &str) -> Option<Vec<f64>> {
    let head = &svg[..svg.find('>')?];
    let width_in: f64 = head.split("width=\"").nth(1)?.split("in\"").next()?.parse().ok()?;
    let view_w: f64 = head.split("viewBox=\"").nth(1)?.split(' ').nth(2)?.parse().ok()?;
    let units_per_inch = view_w / width_in;
    Some(
        svg.split("font-size=\"")
            .skip(1)
            .filter_map(|s| s.split('"').next()?.parse::<f64>().ok())
            .map(|px| px / units_per_inch * 72.0)
            .collect(),
    )
}

/// The texts of an SVG that still hold a `_` or `^` [`markup`] did not turn into a script (a
/// label written outside the notation, or an SVG that was not finished).
pub fn raw_scripts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = t.split_once('>')?.1.split("</text>").next()?;
            let plain: String = body
                .split('<')
                .enumerate()
                .map(|(k, s)| if k == 0 { s } else { s.split_once('>').map_or("", |x| x.1) })
                .collect();
            (plain.contains('_') || plain.contains('^')).then_some(plain)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_printed_in_the_papers_notation() {
        assert_eq!(scientific(1e-4), "10⁻⁴");
        assert_eq!(scientific(2.5e-4), "2.5·10⁻⁴");
        assert_eq!(scientific(0.05), "0.05");
        assert_eq!(scientific(1000.0), "1000");
        assert_eq!(scientific(-1e-6), "−10⁻⁶");
        assert_eq!(power_of_ten(-10), "10⁻¹⁰");
    }

    #[test]
    fn scripts_become_tspans_at_seven_points() {
        let svg = "<svg><text x=\"1\">q_a^0 and w_{3D}, a\\_b</text><text>plain</text></svg>";
        let m = markup(svg);
        let sub = "<tspan baseline-shift=\"sub\" font-size=\"9.723\">";
        let sup = "<tspan baseline-shift=\"super\" font-size=\"9.723\">";
        assert_eq!(
            m,
            format!("<svg><text x=\"1\">q{sub}a</tspan>{sup}0</tspan> and w{sub}3D</tspan>, a_b</text><text>plain</text></svg>")
        );
        assert_eq!(raw_scripts(&markup("<svg><text>q_b</text></svg>")), Vec::<String>::new());
        assert_eq!(raw_scripts("<svg><text>q_b</text></svg>"), vec!["q_b".to_string()]);
    }
}
