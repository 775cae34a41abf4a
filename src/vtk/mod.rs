//! Tissues out to VTK's XML unstructured-grid format (`.vtu`), which ParaView, VisIt and
//! VTK's own readers read, and `.pvd` collections of them (a time series).
//!
//! **Points** are shared: one apical point (`z = h0`) and one basal point (`z = 0`) per vertex
//! column, at the column's position brought into the box by whole periods (points
//! `0 .. n_columns` apical, `n_columns .. 2 n_columns` basal, in column order), then one
//! lateral face centre per junction (`z = h0/2`, the mean of the face's four corners, about
//! which the model splits each lateral face into four triangles, docs/model.md §2), and last the
//! periodic images a cell crossing the box edge needs: a cell is drawn whole, its apical centre in
//! the box, so a column it shares across the edge appears there as an image (the point arrays
//! `column` and `image` name them; [`POINT_DATA`]).
//!
//! **Cells**: one VTK polyhedron (type 42) per model cell, its apical and basal polygons and each
//! lateral face as its four triangles about the face centre, all oriented outwards, grouped by
//! side count (readers that keep one block per cell shape need each shape contiguous; the `cell`
//! array gives each one's index in the state file). Then every junction as two VTK
//! lines (type 3), its apical and its basal edge, with its tension and lengths. One set of cell
//! arrays covers both ([`CELL_DATA`]): `element` tells a cell (0) from an apical (1) or basal (2)
//! junction edge, and an array that does not apply to an element is NaN (floats) or −1 (integer
//! indices) there.
//!
//! **Field data**: `provenance` (the JSON of what wrote the file, a string; also as an XML
//! comment at the top of the file, for a reader without VTK), `box` (L_x, L_y), `h0`, and for a
//! frame of a time series `TimeValue` (its time t, as ParaView reads it).
//!
//! **Encoding**: binary by default, every array in one appended block, zlib-compressed in 32 KiB
//! blocks (VTK's `vtkZLibDataCompressor` layout, UInt64 headers); ASCII on request, floats in
//! Rust's shortest form that reads back to the same bits.

mod document;
mod grid;
mod trajectory;

pub use trajectory::Trajectory;

use crate::state::Tissue;
use document::{Document, Values};
use grid::Grid;
use std::fmt::Write;

/// The point data arrays of a `.vtu` file: name and meaning.
pub const POINT_DATA: &[(&str, &str)] = &[
    (
        "column",
        "the vertex column of an apical or basal point (an index into the state's `columns`); -1 for a face centre",
    ),
    ("layer", "0 basal point, 1 apical point, 2 lateral face centre"),
    ("junction", "the junction of a lateral face centre; -1 for apical and basal points"),
    ("image", "1 for a periodic image (a point repeated for a cell drawn across the box edge), else 0"),
];

/// The cell data arrays of a `.vtu` file, in order: name and meaning. The energies
/// (`energy_<component>`, [`crate::scene::ModelSpec::cell_energies`]) are written only when the
/// model is known.
pub const CELL_DATA: &[(&str, &str)] = &[
    ("element", "0 a model cell (polyhedron), 1 a junction's apical edge, 2 its basal edge (lines)"),
    ("cell", "index of the cell in the state file's `cells`; -1 on junction edges"),
    ("sides", "number of sides (junctions) of the cell, the same apically and basally; -1 on junction edges"),
    ("q_a", "apical shape index p_a / sqrt(a_a)"),
    ("q_b", "basal shape index p_b / sqrt(a_b)"),
    ("apical_area", "a_a, shoelace area of the apical polygon"),
    ("basal_area", "a_b, shoelace area of the basal polygon"),
    ("lateral_area", "a_l, area of the lateral faces (face-centre triangulation)"),
    ("volume", "v, volume enclosed by the triangulated surface"),
    ("inverted", "1 if the apical or basal polygon has non-positive signed area (0 on junction edges)"),
    ("self_overlapping", "1 if the apical polygon intersects itself (0 on junction edges)"),
    ("junction", "index of the junction an edge belongs to (the model's junction order); -1 on cells"),
    ("tension", "the junction's line tension gamma, if the tissue carries tensions (else NaN)"),
    ("length", "length of this edge: l_a for the apical, l_b for the basal one"),
    ("length_mean", "the junction's length (l_a + l_b) / 2, the one T1s compare with their threshold"),
];

/// The cell-data columns that hold integers (the rest are Float64), and their VTK type.
fn integer_type(name: &str) -> Option<&'static str> {
    match name {
        "element" | "inverted" | "self_overlapping" => Some("UInt8"),
        "cell" | "sides" | "junction" => Some("Int64"),
        _ => None,
    }
}

/// How a `.vtu` stores its arrays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Binary, appended, zlib-compressed (VTK's default for XML files; about a tenth of ASCII).
    #[default]
    Binary,
    /// Text, every value readable in the file.
    Ascii,
}

/// Per-cell energies by component, in cell order ([`crate::scene::ModelSpec::cell_energies`]).
pub type CellEnergies = [crate::scene::CellEnergy];

/// The tissue as a `.vtu` document (see the module docs). `energies` adds the energy of every
/// component per cell (`energy_<component>`); `provenance` goes into the field data, with `time`
/// as `TimeValue` when given.
pub fn vtu(
    tissue: &Tissue,
    energies: Option<&CellEnergies>,
    provenance: &serde_json::Value,
    time: Option<f64>,
    encoding: Encoding,
) -> Vec<u8> {
    let grid = Grid::of(tissue, energies);
    let mut doc = Document::new(encoding);
    // The provenance also as a comment at the top, where `head` shows it.
    doc.text.push_str("<?xml version=\"1.0\"?>\n<!-- monolayer tissue; provenance:\n");
    // `--` may not appear inside an XML comment.
    doc.text.push_str(&serde_json::to_string_pretty(provenance).unwrap_or_default().replace("--", "- -"));
    doc.text.push_str(
        "\n-->\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"",
    );
    if encoding == Encoding::Binary {
        doc.text.push_str(" compressor=\"vtkZLibDataCompressor\"");
    }
    doc.text.push_str(">\n<UnstructuredGrid>\n<FieldData>\n");
    let prov = serde_json::to_string(provenance).unwrap_or_default();
    doc.string("provenance", &prov);
    let bx = tissue.periodic_box();
    doc.field("box", &[bx.lx, bx.ly]);
    doc.field("h0", &[tissue.h0()]);
    if let Some(t) = time {
        doc.field("TimeValue", &[t]);
    }
    doc.text.push_str("</FieldData>\n");
    let pts = &grid.points;
    let _ =
        writeln!(doc.text, "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">", pts.points.len(), grid.types.len());
    doc.text.push_str("<PointData>\n");
    doc.array("Int64", "column", 1, Values::I64(&pts.column));
    doc.array("UInt8", "layer", 1, Values::U8(&pts.layer));
    doc.array("Int64", "junction", 1, Values::I64(&pts.junction));
    doc.array("UInt8", "image", 1, Values::U8(&pts.image));
    doc.text.push_str("</PointData>\n<Points>\n");
    let flat: Vec<f64> = pts.points.iter().flatten().copied().collect();
    doc.array("Float64", "Points", 3, Values::F64(&flat));
    doc.text.push_str("</Points>\n<Cells>\n");
    let as_i64 = |v: &[usize]| v.iter().map(|&x| x as i64).collect::<Vec<i64>>();
    doc.array("Int64", "connectivity", 1, Values::I64(&as_i64(&grid.connectivity)));
    doc.array("Int64", "offsets", 1, Values::I64(&as_i64(&grid.offsets)));
    doc.array("UInt8", "types", 1, Values::U8(&grid.types));
    doc.array("Int64", "faces", 1, Values::I64(&as_i64(&grid.faces)));
    doc.array("Int64", "faceoffsets", 1, Values::I64(&grid.face_offsets));
    doc.text.push_str("</Cells>\n<CellData>\n");
    for ((name, _), col) in CELL_DATA.iter().zip(&grid.data) {
        match integer_type(name) {
            Some("UInt8") => doc.array("UInt8", name, 1, Values::U8(&col.iter().map(|&v| v as u8).collect::<Vec<_>>())),
            Some(_) => doc.array("Int64", name, 1, Values::I64(&col.iter().map(|&v| v as i64).collect::<Vec<_>>())),
            None => doc.array("Float64", name, 1, Values::F64(col)),
        }
    }
    for (name, col) in &grid.energy_columns {
        doc.array("Float64", name, 1, Values::F64(col));
    }
    doc.text.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n");
    doc.finish()
}
/// A `.pvd` collection: one `(time, file)` per step, the files relative to the `.pvd`.
pub fn pvd(steps: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, file) in steps {
        let _ = writeln!(s, "<DataSet timestep=\"{t}\" part=\"0\" file=\"{}\"/>", xml_attribute(file));
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

fn xml_attribute(v: &str) -> String {
    v.replace('&', "&amp;").replace('"', "&quot;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Observer;
    use crate::{honeycomb, HoneycombSpec};

    /// Shared points (two per column, one centre per junction, images for the cells across the
    /// box edge), one polyhedron per cell with 2 + 4n faces and two lines per junction; every
    /// face index inside its cell's points; the same numbers in ASCII and binary.
    #[test]
    fn points_are_shared_and_junctions_are_lines() {
        let t = honeycomb(&HoneycombSpec { nx: 4, ny: 4, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
        let doc = String::from_utf8(vtu(
            &t,
            energies(&t).as_deref(),
            &serde_json::json!({"test": "--x"}),
            Some(2.5),
            Encoding::Ascii,
        ))
        .unwrap();
        assert!(doc.contains("- -x") && !doc[..doc.find("-->").unwrap()].contains("--x"));
        let (nc, nj) = (t.n_columns(), t.n_junctions());
        let points = section(&doc, "Points").len() / 3;
        let column = section(&doc, "column");
        let image = section(&doc, "image");
        assert_eq!(column.len(), points);
        assert!(
            column[..2 * nc].iter().enumerate().all(|(i, &c)| c as usize == i % nc),
            "columns first, apical then basal"
        );
        assert!(image[..2 * nc + nj].iter().all(|&i| i == 0.0) && image[2 * nc + nj..].iter().all(|&i| i == 1.0));
        assert!(points > 2 * nc + nj, "a 4x4 honeycomb has cells across the box edge");
        let n_elements = t.n_cells() + 2 * nj;
        assert!(doc.contains(&format!("NumberOfPoints=\"{points}\" NumberOfCells=\"{n_elements}\"")));
        let types = section(&doc, "types");
        assert_eq!(types.iter().filter(|&&x| x == 42.0).count(), t.n_cells());
        assert_eq!(types.iter().filter(|&&x| x == 3.0).count(), 2 * nj);
        for name in CELL_DATA.iter().chain(POINT_DATA).map(|(n, _)| *n).chain([
            "energy_lateral",
            "energy_perimeter",
            "energy_volume",
        ]) {
            assert!(doc.contains(&format!("Name=\"{name}\"")), "{name}");
        }
        let faces = section(&doc, "faces");
        assert_eq!(faces[0], 26.0);
        assert!(faces.iter().all(|&f| f < points as f64));
        let volume = section(&doc, "volume");
        assert!(volume[..t.n_cells()].iter().all(|v| (v - 1.0).abs() < 0.1));
        assert!(volume[t.n_cells()..].iter().all(|v| v.is_nan()));
        let lengths = crate::geometry::junction_edge_lengths(&t);
        assert_eq!(section(&doc, "length")[t.n_cells()..t.n_cells() + 2], [lengths[0][0], lengths[0][1]]);
        assert_eq!(section(&doc, "TimeValue"), [2.5]);
        assert!(doc.contains("Name=\"provenance\""));
        // Binary: the same arrays, compressed, a fraction of the size.
        let bin = vtu(&t, energies(&t).as_deref(), &serde_json::json!({}), None, Encoding::Binary);
        assert!(bin.len() * 2 < doc.len(), "{} vs {}", bin.len(), doc.len());
    }

    /// A stage restarted at a smaller Δt discards its earlier attempt's frames; a stage's end is
    /// written once (not again when its last step was a frame).
    #[test]
    fn a_restarted_stage_replaces_its_frames() {
        let t = honeycomb(&HoneycombSpec { nx: 4, ny: 4, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
        let dir = std::env::temp_dir().join(format!("monolayer-vtk-{}", std::process::id()));
        let mut w = Trajectory::new(&dir, 2, None, serde_json::json!({})).unwrap();
        w.stage_started(0, 0);
        for step in 0..5 {
            w.observe_tissue(step, step as f64, &t);
        }
        assert_eq!(w.frames.len(), 3);
        w.stage_started(0, 1);
        assert!(w.frames.is_empty() && !dir.join("frame_000000.vtu").exists());
        for step in 0..3 {
            w.observe_tissue(step, step as f64, &t);
        }
        w.stage_ended(0, &t);
        w.stage_started(1, 0);
        w.stage_ended(1, &t);
        let names: Vec<&str> = w.frames.iter().map(|f| f.1.as_str()).collect();
        assert_eq!(names, ["frame_000003.vtu", "frame_000004.vtu", "frame_000005.vtu"]);
        assert_eq!(w.finish().unwrap(), 3);
        let pvd = std::fs::read_to_string(dir.join("trajectory.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet").count(), 3);
        // Times run on over the stages; a stage without time steps (FIRE) adds none.
        assert!(pvd.contains("timestep=\"0\"") && pvd.matches("timestep=\"2\"").count() == 2, "{pvd}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    fn energies(t: &Tissue) -> Option<Vec<crate::scene::CellEnergy>> {
        let spec: crate::scene::ModelSpec = toml::from_str("qa0 = 3.8").unwrap();
        spec.cell_energies(t).unwrap()
    }

    fn section(doc: &str, name: &str) -> Vec<f64> {
        let start = doc.find(&format!("Name=\"{name}\"")).unwrap_or_else(|| panic!("{name}"));
        let body = &doc[start..];
        let body = &body[body.find('>').unwrap() + 1..body.find("</DataArray>").unwrap()];
        body.split_whitespace().map(|v| if v == "NaN" { f64::NAN } else { v.parse().unwrap() }).collect()
    }
}
