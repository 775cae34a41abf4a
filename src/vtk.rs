//! Tissues out to VTK's XML unstructured-grid format (`.vtu`), which ParaView, VisIt and meshio
//! read, and `.pvd` collections of them (a time series).
//!
//! Every cell is one VTK polyhedron (cell type 42) with its own points: its apical polygon at
//! `z = h0`, its basal polygon at `z = 0`, and each lateral face split about its centre into the
//! four triangles the model's lateral energy uses (docs/model.md §2), so that a viewer sees the
//! twist of a non-planar lateral face as the model does. The faces are oriented outwards. A cell is
//! written unwrapped (its ring is contiguous, whatever the periodic box) and translated by whole
//! box periods so that its apical centre lies in the box: the cells tile the box without spikes
//! across it, and a cell crossing the boundary sticks out of it.
//!
//! Points per cell: `n` apical, then `n` basal, then the `n` lateral face centres (at
//! `z = h0/2`), for a cell of `n` sides. The cells are written grouped by side count, in the
//! state file's order within a group (the `cell` array gives each one's index there), because
//! readers that keep one block per cell shape (meshio) need each shape's cells contiguous. Cell
//! data: see [`CELL_DATA`].

use crate::geometry::measure_cell;
use crate::observables::polygon_self_intersects;
use crate::state::Tissue;
use crate::terms::MonolayerParams;
use std::fmt::Write;

/// The cell data arrays of a `.vtu` file, in order: name and meaning. The energies are written
/// only when the model's parameters are known.
pub const CELL_DATA: &[(&str, &str)] = &[
    ("cell", "index of the cell in the state file's `cells`"),
    ("sides", "number of sides (junctions) of the cell, the same apically and basally"),
    ("q_a", "apical shape index p_a / sqrt(a_a)"),
    ("q_b", "basal shape index p_b / sqrt(a_b)"),
    ("apical_area", "a_a, shoelace area of the apical polygon"),
    ("basal_area", "a_b, shoelace area of the basal polygon"),
    ("lateral_area", "a_l, area of the lateral faces (face-centre triangulation)"),
    ("volume", "v, volume enclosed by the triangulated surface"),
    ("inverted", "1 if the apical or basal polygon has non-positive signed area"),
    ("self_overlapping", "1 if the apical polygon intersects itself"),
    ("energy_lateral", "a_l / 2 (lateral tension 1), if the model is known"),
    ("energy_perimeter", "k_p (p_a - p_a0)^2, if the model is known"),
    ("energy_volume", "k_V (v - 1)^2, if the model is known"),
];

/// VTK's cell type of a general polyhedron.
const VTK_POLYHEDRON: u8 = 42;

/// The tissue as a `.vtu` document. `params` (the 3D model's k_p, k_V, q_a0) adds the energy of
/// every term per cell; `provenance` is written as an XML comment at the top.
pub fn vtu(tissue: &Tissue, params: Option<&MonolayerParams>, provenance: &serde_json::Value) -> String {
    let h0 = tissue.h0();
    let bx = tissue.periodic_box();
    let n_cells = tissue.n_cells();
    let mut points: Vec<[f64; 3]> = Vec::new();
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(n_cells);
    let mut faces: Vec<usize> = Vec::new();
    let mut face_offsets = Vec::with_capacity(n_cells);
    let mut data: Vec<Vec<f64>> = vec![Vec::with_capacity(n_cells); CELL_DATA.len()];
    // Grouped by side count: readers that keep one block per cell shape (meshio) need each
    // shape's cells contiguous.
    let mut order: Vec<usize> = (0..n_cells).collect();
    order.sort_by_key(|&c| (tissue.cells()[c].len(), c));
    for c in order {
        let ring: Vec<[f64; 4]> = tissue.cell_points(c).collect();
        let n = ring.len();
        // Whole periods that bring the apical centre into the box.
        let centre = ring.iter().fold([0.0; 2], |s, p| [s[0] + p[0] / n as f64, s[1] + p[1] / n as f64]);
        let shift = [-(centre[0] / bx.lx).floor() * bx.lx, -(centre[1] / bx.ly).floor() * bx.ly];
        let first = points.len();
        points.extend(ring.iter().map(|p| [p[0] + shift[0], p[1] + shift[1], h0]));
        points.extend(ring.iter().map(|p| [p[2] + shift[0], p[3] + shift[1], 0.0]));
        for k in 0..n {
            let (p, q) = (ring[k], ring[(k + 1) % n]);
            let mid = |i: usize, s: f64| 0.25 * (p[i] + q[i] + p[i + 2] + q[i + 2]) + s;
            points.push([mid(0, shift[0]), mid(1, shift[1]), 0.5 * h0]);
        }
        connectivity.extend(first..points.len());
        offsets.push(connectivity.len());
        let (a, b, m) = (|k: usize| first + k % n, |k: usize| first + n + k % n, |k: usize| first + 2 * n + k);
        faces.push(2 + 4 * n);
        faces.push(n);
        faces.extend((0..n).map(a));
        faces.push(n);
        faces.extend((0..n).rev().map(b));
        for k in 0..n {
            // Outward for a counter-clockwise ring: a_{k+1} → a_k → b_k → b_{k+1}, about the centre.
            for [u, v] in [[a(k + 1), a(k)], [a(k), b(k)], [b(k), b(k + 1)], [b(k + 1), a(k + 1)]] {
                faces.extend([3, u, v, m(k)]);
            }
        }
        face_offsets.push(faces.len());
        let g = measure_cell(tissue, c);
        let apical: Vec<[f64; 2]> = ring.iter().map(|p| [p[0], p[1]]).collect();
        let mut row = vec![
            c as f64,
            n as f64,
            g.apical_shape_index(),
            g.basal_shape_index(),
            g.apical_area,
            g.basal_area,
            g.lateral_area,
            g.volume,
            f64::from(u8::from(g.apical_area <= 0.0 || g.basal_area <= 0.0)),
            f64::from(u8::from(polygon_self_intersects(&apical))),
        ];
        if let Some(p) = params {
            let dp = g.apical_perimeter - p.target_perimeter(h0);
            row.extend([0.5 * g.lateral_area, p.kp * dp * dp, p.kv * (g.volume - 1.0) * (g.volume - 1.0)]);
        }
        for (column, v) in data.iter_mut().zip(row) {
            column.push(v);
        }
    }
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n<!-- monolayer tissue; provenance:\n");
    // `--` may not appear inside an XML comment.
    s.push_str(&serde_json::to_string_pretty(provenance).unwrap_or_default().replace("--", "- -"));
    s.push_str("\n-->\n");
    s.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
    );
    s.push_str("<UnstructuredGrid>\n");
    let _ = writeln!(s, "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{n_cells}\">", points.len());
    s.push_str("<Points>\n");
    array(&mut s, "Float64", "Points", 3, points.iter().flatten());
    s.push_str("</Points>\n<Cells>\n");
    array(&mut s, "Int64", "connectivity", 1, connectivity.iter());
    array(&mut s, "Int64", "offsets", 1, offsets.iter());
    array(&mut s, "UInt8", "types", 1, std::iter::repeat_n(&VTK_POLYHEDRON, n_cells));
    array(&mut s, "Int64", "faces", 1, faces.iter());
    array(&mut s, "Int64", "faceoffsets", 1, face_offsets.iter());
    s.push_str("</Cells>\n<CellData>\n");
    for ((name, _), column) in CELL_DATA.iter().zip(&data) {
        if column.is_empty() && n_cells > 0 {
            continue;
        }
        match *name {
            "cell" | "sides" => array(&mut s, "Int64", name, 1, column.iter().map(|&v| v as i64)),
            "inverted" | "self_overlapping" => array(&mut s, "UInt8", name, 1, column.iter().map(|&v| v as u8)),
            _ => array(&mut s, "Float64", name, 1, column.iter()),
        }
    }
    s.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}

/// One ASCII data array; floats in Rust's shortest representation that reads back to the same bits.
fn array<T: std::fmt::Display>(
    s: &mut String,
    ty: &str,
    name: &str,
    components: usize,
    values: impl Iterator<Item = T>,
) {
    let _ = write!(s, "<DataArray type=\"{ty}\" Name=\"{name}\"");
    if components > 1 {
        let _ = write!(s, " NumberOfComponents=\"{components}\"");
    }
    s.push_str(" format=\"ascii\">\n");
    for (i, v) in values.enumerate() {
        let sep = if i % (6 * components) == 6 * components - 1 { '\n' } else { ' ' };
        let _ = write!(s, "{v}{sep}");
    }
    s.push_str("\n</DataArray>\n");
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
    use crate::{honeycomb, HoneycombSpec};

    /// The document's counts and arrays match the tissue: one polyhedron per cell with 2 + 4n
    /// faces, 3n points, every face index inside its cell's points.
    #[test]
    fn one_polyhedron_per_cell_with_its_own_points() {
        let t = honeycomb(&HoneycombSpec { nx: 4, ny: 4, h0: 1.5, jitter: 0.05, seed: 1 }).unwrap();
        let doc = vtu(&t, Some(&MonolayerParams::default()), &serde_json::json!({"test": "--x"}));
        assert!(doc.contains("NumberOfPoints=\"288\" NumberOfCells=\"16\""), "{}", &doc[..400]);
        assert!(doc.contains("- -x") && !doc[..doc.find("-->").unwrap()].contains("--x"));
        for (name, _) in CELL_DATA {
            assert!(doc.contains(&format!("Name=\"{name}\"")), "{name}");
        }
        let faces = section(&doc, "faces");
        assert_eq!(faces[0], 26.0);
        assert_eq!(section(&doc, "faceoffsets").len(), 16);
        assert!(section(&doc, "volume").iter().all(|v| (v - 1.0).abs() < 0.1));
    }

    fn section(doc: &str, name: &str) -> Vec<f64> {
        let start = doc.find(&format!("Name=\"{name}\"")).unwrap();
        let body = &doc[start..];
        let body = &body[body.find('>').unwrap() + 1..body.find("</DataArray>").unwrap()];
        body.split_whitespace().map(|v| v.parse().unwrap()).collect()
    }
}
