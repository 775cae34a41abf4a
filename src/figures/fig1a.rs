//! Fig. 1 a: the 3D cells themselves. A patch of the relaxed disordered tissue at q_a0 = 3 and
//! 3.95, seen obliquely from above: apical polygons (at z = h0) coloured by side count, lateral
//! faces shaded by their orientation, the basal polygons (z = 0) beneath. The paper's panel is a
//! schematic; this one draws the model's own cells, so the twist of the lateral faces and the
//! different apical and basal shapes at 3.95 are visible as computed.
//!
//! Runs: the two scenes of Fig. 1 b, c (no runs of its own).
//!
//! The projection is drawing, not numerics: a rotation about z, a tilt, and faces painted far to
//! near (painter's algorithm). A lateral quadrilateral is drawn as the model splits it, four
//! triangles about its centre, shaded as one face by its mean normal, and left out where it faces
//! away from the eye (a back face of a non-convex cell would otherwise poke out beside it).

use super::print::{font, side_color, side_entries, Sheet, LABEL_PT, LETTER_PT, TWO_COLUMNS};
use super::{plot_error, FigureDef, Preset, Rendered};
use crate::state::Tissue;
use crate::studies::sweep::{at_label, ShapeSweep};
use crate::studies::{Parts, RunSet};
use anyhow::Result;
use plotters::prelude::*;
use plotters::style::FontStyle;
use serde::Serialize;

/// The registry entry.
pub const FIGURE: FigureDef = FigureDef {
    id: "fig1a",
    about: "Fig. 1 a: a patch of the relaxed 3D cells at q_a0 = 3 and 3.95 (oblique view)",
    parts,
    render,
    timed: false,
    adaptive: None,
};

const QA0: [f64; 2] = [3.0, 3.95];

/// Cells whose apical centre lies within this distance of the box centre are drawn (about 30
/// cells at h0 = 1.5).
const PATCH_RADIUS: f64 = 2.6;

/// The runs, one part per panel.
fn parts(preset: Preset) -> Parts {
    ShapeSweep::DISORDERED.parts_at(preset, &QA0)
}

/// A face to paint: its projected corners, depth (larger is nearer), fill and whether its outline
/// is drawn (the lateral triangles are filled only; their quadrilateral is outlined).
struct Face {
    corners: Vec<(i32, i32)>,
    depth: f64,
    fill: Option<RGBColor>,
    outline: bool,
}

/// The oblique view: rotation by 30° about z, then a tilt of 55° from the vertical; `scale`
/// pixels per unit length, `origin` the screen point of the patch centre.
#[derive(Clone, Copy)]
struct View {
    cos_r: f64,
    sin_r: f64,
    cos_t: f64,
    sin_t: f64,
    scale: f64,
    origin: (f64, f64),
}

impl View {
    fn new(scale: f64, origin: (f64, f64)) -> Self {
        let (r, t) = (30f64.to_radians(), 55f64.to_radians());
        Self { cos_r: r.cos(), sin_r: r.sin(), cos_t: t.cos(), sin_t: t.sin(), scale, origin }
    }

    /// Screen point and depth of `p` (relative to the patch centre).
    fn project(&self, p: [f64; 3]) -> ((i32, i32), f64) {
        let ((x, y), depth) = self.unscaled(p);
        (((self.origin.0 + self.scale * x).round() as i32, (self.origin.1 - self.scale * y).round() as i32), depth)
    }

    /// Screen coordinates (right, up) in units of length, and depth.
    fn unscaled(&self, p: [f64; 3]) -> ((f64, f64), f64) {
        let x = self.cos_r * p[0] - self.sin_r * p[1];
        let y = self.sin_r * p[0] + self.cos_r * p[1];
        // Seen from −y, tilted: up on the screen is z·sin t + y·cos t; depth grows towards the eye.
        let up = p[2] * self.sin_t + y * self.cos_t;
        ((x, up), p[2] * self.cos_t - y * self.sin_t)
    }

    /// The direction towards the eye.
    fn eye(&self) -> [f64; 3] {
        [-self.sin_t * self.sin_r, -self.sin_t * self.cos_r, self.cos_t]
    }

    /// This view scaled and placed so that the patch's screen extent `(x0, x1, y0, y1)` (from
    /// [`View::unscaled`]) fills `(w, h)` pixels less a margin.
    fn fitted(&self, (x0, x1, y0, y1): (f64, f64, f64, f64), (w, h): (f64, f64), margin: f64) -> Self {
        let scale = ((w - 2.0 * margin) / (x1 - x0)).min((h - 2.0 * margin) / (y1 - y0));
        let origin = (w / 2.0 - scale * (x0 + x1) / 2.0, h / 2.0 + scale * (y0 + y1) / 2.0);
        Self { scale, origin, ..*self }
    }
}

/// The cells of `tissue` near its centre: for each, its apical and basal rings at the periodic
/// image nearest the box centre, relative to that centre.
type Rings = Vec<(usize, Vec<[f64; 3]>, Vec<[f64; 3]>)>;

fn patch(tissue: &Tissue) -> Rings {
    let bx = tissue.periodic_box();
    let h0 = tissue.h0();
    let centre = [0.5 * bx.lx, 0.5 * bx.ly];
    let mut out = Vec::new();
    for c in 0..tissue.n_cells() {
        let ring: Vec<[f64; 4]> = tissue.cell_points(c).collect();
        let n = ring.len();
        let mean = ring.iter().fold([0.0; 2], |s, p| [s[0] + p[0] / n as f64, s[1] + p[1] / n as f64]);
        // The periodic image of the cell nearest the box centre.
        let shift = [
            ((centre[0] - mean[0]) / bx.lx).round() * bx.lx - centre[0],
            ((centre[1] - mean[1]) / bx.ly).round() * bx.ly - centre[1],
        ];
        let m = [mean[0] + shift[0], mean[1] + shift[1]];
        if m[0].hypot(m[1]) > PATCH_RADIUS {
            continue;
        }
        let top: Vec<[f64; 3]> = ring.iter().map(|p| [p[0] + shift[0], p[1] + shift[1], h0]).collect();
        let bottom: Vec<[f64; 3]> = ring.iter().map(|p| [p[2] + shift[0], p[3] + shift[1], 0.0]).collect();
        out.push((c, top, bottom));
    }
    out
}

/// The patch's extent on the screen, in [`View::unscaled`] coordinates.
fn extent(rings: &Rings, view: &View) -> (f64, f64, f64, f64) {
    let pts = rings.iter().flat_map(|(_, t, b)| t.iter().chain(b)).map(|&p| view.unscaled(p).0);
    pts.fold((f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY), |(a, b, c, d), (x, y)| {
        (a.min(x), b.max(x), c.min(y), d.max(y))
    })
}

/// The faces of the patch's cells, in painting order.
fn patch_faces(rings: &Rings, view: &View) -> Vec<Face> {
    let light = {
        let l = [-0.4f64, -0.7, 0.6];
        let n = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        [l[0] / n, l[1] / n, l[2] / n]
    };
    let eye = view.eye();
    let mut faces = Vec::new();
    for (_, top, bottom) in rings {
        let n = top.len();
        let axis = [0, 1].map(|d| (top.iter().chain(bottom).map(|p| p[d]).sum::<f64>()) / (2 * n) as f64);
        let polygon = |pts: &[[f64; 3]], fill: RGBColor| {
            let projected: Vec<((i32, i32), f64)> = pts.iter().map(|&p| view.project(p)).collect();
            let depth = projected.iter().map(|p| p.1).sum::<f64>() / projected.len() as f64;
            Face { corners: projected.iter().map(|p| p.0).collect(), depth, fill: Some(fill), outline: true }
        };
        let basal_fill = side_color(n).mix_with(WHITE, 0.55);
        faces.push(Face { depth: f64::NEG_INFINITY, ..polygon(bottom, basal_fill) });
        for k in 0..n {
            let kn = (k + 1) % n;
            let quad = [top[k], top[kn], bottom[kn], bottom[k]];
            let mid = [0, 1, 2].map(|d| quad.iter().map(|p| p[d]).sum::<f64>() / 4.0);
            // The quad's mean normal (sum of its triangles'), turned outward from the cell's axis.
            let mut normal = [0.0; 3];
            for i in 0..4 {
                let (a, b) = (quad[i], quad[(i + 1) % 4]);
                let (u, v) = ([0, 1, 2].map(|d| a[d] - mid[d]), [0, 1, 2].map(|d| b[d] - mid[d]));
                let cross = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
                normal = [0, 1, 2].map(|d| normal[d] + cross[d]);
            }
            let out = [mid[0] - axis[0], mid[1] - axis[1], 0.0];
            let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            if dot(normal, out) < 0.0 {
                normal = normal.map(|x| -x);
            }
            if dot(normal, eye) <= 0.0 {
                continue; // faces away from the eye
            }
            let len = dot(normal, normal).sqrt().max(1e-300);
            let lambert = (dot(normal, light) / len).abs();
            let g = (95.0 + 140.0 * lambert) as u8;
            let fill = RGBColor(g, g, (g as f64 * 1.04).min(255.0) as u8);
            let outline = polygon(&quad, WHITE);
            let depth = outline.depth;
            for i in 0..4 {
                let (a, b) = (quad[i], quad[(i + 1) % 4]);
                faces.push(Face { depth, outline: false, ..polygon(&[a, b, mid], fill) });
            }
            // Drawn right after its triangles (the sort is stable).
            faces.push(Face { fill: None, ..outline });
        }
        faces.push(Face { depth: f64::INFINITY, ..polygon(top, side_color(n)) });
    }
    // Far to near: basal polygons first, apical ones last.
    faces.sort_by(|a, b| a.depth.total_cmp(&b.depth));
    faces
}

trait Mix {
    fn mix_with(self, other: RGBColor, t: f64) -> RGBColor;
}

impl Mix for RGBColor {
    fn mix_with(self, o: RGBColor, t: f64) -> RGBColor {
        let m = |a: u8, b: u8| (a as f64 * (1.0 - t) + b as f64 * t).round() as u8;
        RGBColor(m(self.0, o.0), m(self.1, o.1), m(self.2, o.2))
    }
}

/// A row of `fig1a.csv`: the cells one panel shows and their mean shape indices.
#[derive(Default, Serialize)]
struct ShownRow {
    panel: &'static str,
    qa0: f64,
    cells_shown: usize,
    qa_mean_shown: f64,
    qb_mean_shown: f64,
}

fn render(inputs: &RunSet) -> Result<Rendered> {
    let mut table = Vec::new();
    let mut patches = Vec::new();
    for &q in &QA0 {
        let r = inputs.only(&at_label(q))?;
        let tissue = r.state.clone().into_computed_tissue()?;
        let rings = patch(&tissue);
        let cells: Vec<usize> = rings.iter().map(|r| r.0).collect();
        let g: Vec<_> = cells.iter().map(|&c| crate::geometry::measure_cell(&tissue, c)).collect();
        let mean = |f: &dyn Fn(&crate::geometry::CellGeometry) -> f64| g.iter().map(f).sum::<f64>() / g.len() as f64;
        table.push(ShownRow {
            panel: "a",
            qa0: q,
            cells_shown: cells.len(),
            qa_mean_shown: mean(&|c| c.apical_shape_index()),
            qb_mean_shown: mean(&|c| c.basal_shape_index()),
        });
        patches.push((q, rings));
    }
    let sides = patches.iter().flat_map(|(_, rings)| rings.iter().map(|r| r.1.len()));
    let sheet = Sheet {
        width_in: TWO_COLUMNS,
        panels_in: 2.9,
        grid: (1, 2),
        legend: side_entries(sides, false),
        notes: vec!["apical polygons coloured by their number of sides n, lateral faces shaded by their orientation; the relaxed cells near the box centre".into()],
    };
    let svg = sheet.render(|areas| {
        for (k, (area, (q, rings))) in areas.iter().zip(&patches).enumerate() {
            let (aw, ah) = area.dim_in_pixel();
            let top = (LETTER_PT / 72.0 * super::print::DPI * 1.6) as u32;
            let view = View::new(1.0, (0.0, 0.0));
            let view = view.fitted(extent(rings, &view), (aw as f64, (ah - top) as f64), 6.0);
            let view = View { origin: (view.origin.0, view.origin.1 + top as f64), ..view };
            for f in &patch_faces(rings, &view) {
                if let Some(fill) = f.fill {
                    // A thin stroke of the fill closes the hairline gaps between the triangles.
                    area.draw(&Polygon::new(f.corners.clone(), fill.filled())).map_err(plot_error)?;
                    if !f.outline {
                        let mut edge = f.corners.clone();
                        edge.push(f.corners[0]);
                        area.draw(&PathElement::new(edge, fill.stroke_width(1))).map_err(plot_error)?;
                    }
                }
                if f.outline {
                    let mut outline = f.corners.clone();
                    outline.push(f.corners[0]);
                    area.draw(&PathElement::new(outline, RGBColor(40, 40, 40).stroke_width(1))).map_err(plot_error)?;
                }
            }
            let letter = if k == 0 { "a" } else { "" };
            area.draw(&Text::new(letter, (2, 2), ("sans-serif", font(LETTER_PT), FontStyle::Bold)))
                .map_err(plot_error)?;
            let title = format!("3D cells, q_a^0 = {q}");
            area.draw(&Text::new(title, (18, 4), ("sans-serif", font(LABEL_PT)))).map_err(plot_error)?;
        }
        Ok(())
    })?;
    Ok(Rendered::one(svg, crate::table::to_csv(&table)?))
}
