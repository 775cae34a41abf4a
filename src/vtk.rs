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

use crate::dynamics::Observer;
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

/// A run written as a VTK time series in a folder: `frame_NNNNNN.vtu`, one every `every` Euler
/// steps (and the state each stage hands on), and `trajectory.pvd` listing them, rewritten after
/// every frame so that an interrupted run leaves a valid series. The `.pvd`'s timestep is the
/// frame's number; each frame's provenance comment gives its stage, step and time.
///
/// As an [`Observer`] of a scene it follows the scene's stages: an attempt of a stage that the
/// stability guard stopped is discarded (its frames are deleted) when the stage restarts at a
/// smaller Δt.
#[derive(Debug)]
pub struct Trajectory {
    dir: std::path::PathBuf,
    every: u64,
    params: Option<MonolayerParams>,
    provenance: serde_json::Value,
    frames: Vec<(f64, String)>,
    stage: usize,
    stage_first_frame: usize,
    /// Whether the newest frame shows the current state (nothing moved since).
    current: bool,
    written: u64,
    error: Option<anyhow::Error>,
}

impl Trajectory {
    /// A writer into `dir` (created), a frame every `every` steps (at least 1).
    pub fn new(
        dir: &std::path::Path,
        every: u64,
        params: Option<MonolayerParams>,
        provenance: serde_json::Value,
    ) -> anyhow::Result<Self> {
        if every == 0 {
            anyhow::bail!("every = 0 is out of range: a frame every N >= 1 steps");
        }
        std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("creating {}: {e}", dir.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            every,
            params,
            provenance,
            frames: Vec::new(),
            stage: 0,
            stage_first_frame: 0,
            current: false,
            written: 0,
            error: None,
        })
    }

    /// Writes a frame of `tissue` at step `step` and time `t` of the current stage.
    pub fn frame(&mut self, tissue: &Tissue, step: u64, t: f64) -> anyhow::Result<()> {
        self.write(tissue, serde_json::json!({"stage": self.stage, "step": step, "t": t}))
    }

    fn write(&mut self, tissue: &Tissue, frame: serde_json::Value) -> anyhow::Result<()> {
        let name = format!("frame_{:06}.vtu", self.written);
        let mut prov = self.provenance.clone();
        prov["frame"] = frame;
        let doc = vtu(tissue, self.params.as_ref(), &prov);
        crate::io_util::write_atomic(&self.dir.join(&name), doc.as_bytes())?;
        self.written += 1;
        self.frames.push((self.frames.len() as f64, name));
        self.current = true;
        self.write_pvd()
    }

    fn write_pvd(&self) -> anyhow::Result<()> {
        crate::io_util::write_atomic(&self.dir.join("trajectory.pvd"), pvd(&self.frames).as_bytes())
    }

    /// The frames written, or the first error met while writing them as an observer.
    pub fn finish(self) -> anyhow::Result<usize> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.frames.len()),
        }
    }

    fn record(&mut self, result: anyhow::Result<()>) {
        if let (Err(e), None) = (result, &self.error) {
            self.error = Some(e);
        }
    }
}

impl Observer for Trajectory {
    fn observe(&mut self, _: u64, _: f64, _: &crate::terms::Evaluation) {}

    fn observe_tissue(&mut self, step: u64, t: f64, tissue: &Tissue) {
        self.current = false;
        if step.is_multiple_of(self.every) && self.error.is_none() {
            let r = self.frame(tissue, step, t);
            self.record(r);
        }
    }

    fn stage_started(&mut self, stage: usize, attempt: u32) {
        if attempt > 0 {
            for (_, name) in self.frames.drain(self.stage_first_frame..) {
                let _ = std::fs::remove_file(self.dir.join(name));
            }
            let r = self.write_pvd();
            self.record(r);
        } else {
            self.stage_first_frame = self.frames.len();
        }
        self.stage = stage;
        self.current = false;
    }

    fn stage_ended(&mut self, _: usize, tissue: &Tissue) {
        if !self.current && self.error.is_none() {
            let r = self.write(tissue, serde_json::json!({"stage": self.stage, "end_of_stage": true}));
            self.record(r);
        }
    }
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
        std::fs::remove_dir_all(dir).unwrap();
    }

    fn section(doc: &str, name: &str) -> Vec<f64> {
        let start = doc.find(&format!("Name=\"{name}\"")).unwrap();
        let body = &doc[start..];
        let body = &body[body.find('>').unwrap() + 1..body.find("</DataArray>").unwrap()];
        body.split_whitespace().map(|v| v.parse().unwrap()).collect()
    }
}
