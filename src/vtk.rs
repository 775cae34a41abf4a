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

use crate::dynamics::Observer;
use crate::geometry::measure_cell;
use crate::observables::polygon_self_intersects;
use crate::state::Tissue;
use std::collections::BTreeMap;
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

/// VTK's cell type of a general polyhedron.
const VTK_POLYHEDRON: u8 = 42;
/// VTK's cell type of a line.
const VTK_LINE: u8 = 3;

/// How a `.vtu` stores its arrays.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Binary, appended, zlib-compressed (VTK's default for XML files; about a tenth of ASCII).
    #[default]
    Binary,
    /// Text, every value readable in the file.
    Ascii,
}

/// Points shared between cells, each created once per (column or junction, box image).
struct PointSet {
    points: Vec<[f64; 3]>,
    column: Vec<i64>,
    layer: Vec<u8>,
    junction: Vec<i64>,
    image: Vec<u8>,
    /// `(column, image) → (apical, basal)` of the periodic images.
    images: BTreeMap<(u32, [i64; 2]), (usize, usize)>,
    /// `(junction, image of its first column) → face centre`.
    centres: BTreeMap<(u32, [i64; 2]), usize>,
    /// The image of every column's own (in-box) points.
    home: Vec<[i64; 2]>,
}

impl PointSet {
    fn new(t: &Tissue) -> Self {
        let bx = t.periodic_box();
        let n = t.n_columns();
        let home: Vec<[i64; 2]> =
            t.columns().iter().map(|p| [-(p[0] / bx.lx).floor() as i64, -(p[1] / bx.ly).floor() as i64]).collect();
        let mut s = Self {
            points: Vec::with_capacity(2 * n + t.n_junctions()),
            column: Vec::new(),
            layer: Vec::new(),
            junction: Vec::new(),
            image: Vec::new(),
            images: BTreeMap::new(),
            centres: BTreeMap::new(),
            home,
        };
        for (layer, z) in [(1u8, t.h0()), (0u8, 0.0)] {
            for j in 0..n {
                let p = s.position(t, j as u32, s.home[j], layer == 1);
                s.push([p[0], p[1], z], j as i64, layer, -1, 0);
            }
        }
        s
    }

    fn push(&mut self, p: [f64; 3], column: i64, layer: u8, junction: i64, image: u8) -> usize {
        self.points.push(p);
        self.column.push(column);
        self.layer.push(layer);
        self.junction.push(junction);
        self.image.push(image);
        self.points.len() - 1
    }

    /// The in-plane position of column `j`'s apical or basal point at box image `image`.
    fn position(&self, t: &Tissue, j: u32, image: [i64; 2], apical: bool) -> [f64; 2] {
        let bx = t.periodic_box();
        let c = t.columns()[j as usize];
        let (x, y) = if apical { (c[0], c[1]) } else { (c[2], c[3]) };
        [x + image[0] as f64 * bx.lx, y + image[1] as f64 * bx.ly]
    }

    /// Apical and basal point of column `j` at absolute box image `image`.
    fn column_points(&mut self, t: &Tissue, j: u32, image: [i64; 2]) -> (usize, usize) {
        let n = t.n_columns();
        if image == self.home[j as usize] {
            return (j as usize, n + j as usize);
        }
        if let Some(&pair) = self.images.get(&(j, image)) {
            return pair;
        }
        let (a, b) = (self.position(t, j, image, true), self.position(t, j, image, false));
        let ia = self.push([a[0], a[1], t.h0()], j as i64, 1, -1, 1);
        let ib = self.push([b[0], b[1], 0.0], j as i64, 0, -1, 1);
        self.images.insert((j, image), (ia, ib));
        (ia, ib)
    }

    /// The lateral face centre of junction `k`, whose first column is at box image `image`.
    fn centre(&mut self, t: &Tissue, k: u32, image: [i64; 2]) -> usize {
        if let Some(&i) = self.centres.get(&(k, image)) {
            return i;
        }
        let jn = &t.topology().junctions[k as usize];
        let second = [image[0] + i64::from(jn.image[0]), image[1] + i64::from(jn.image[1])];
        let (p, q) = (self.position(t, jn.cols[0], image, true), self.position(t, jn.cols[1], second, true));
        let (u, v) = (self.position(t, jn.cols[0], image, false), self.position(t, jn.cols[1], second, false));
        let mid = |i: usize| 0.25 * (p[i] + q[i] + u[i] + v[i]);
        // The first centre of a junction is its own, the others images.
        let is_image = u8::from(self.centres.range((k, [i64::MIN; 2])..=(k, [i64::MAX; 2])).next().is_some());
        let i = self.push([mid(0), mid(1), 0.5 * t.h0()], -1, 2, i64::from(k), is_image);
        self.centres.insert((k, image), i);
        i
    }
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
    let bx = tissue.periodic_box();
    let topo = tissue.topology();
    let mut energy_columns: Vec<(String, Vec<f64>)> =
        energies.unwrap_or(&[]).iter().map(|(name, _)| (format!("energy_{name}"), Vec::new())).collect();
    let n_cells = tissue.n_cells();
    let mut pts = PointSet::new(tissue);
    // Every centre of a junction that is its own comes first (in junction order): the face
    // centres are points 2 n_columns .. 2 n_columns + n_junctions, images after them.
    for (k, jn) in topo.junctions.iter().enumerate() {
        let e = topo.junction_entry[k][0] as usize;
        let c = jn.cells[0] as usize;
        let image = add(cell_image(tissue, c), ring_image(topo, e));
        pts.centre(tissue, k as u32, image);
    }
    let mut connectivity: Vec<usize> = Vec::new();
    let mut offsets = Vec::new();
    let mut types = Vec::new();
    let mut faces: Vec<usize> = Vec::new();
    let mut face_offsets: Vec<i64> = Vec::new();
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); CELL_DATA.len()];
    let column = |name: &str| CELL_DATA.iter().position(|(n, _)| *n == name).expect("a cell array");
    let mut order: Vec<usize> = (0..n_cells).collect();
    order.sort_by_key(|&c| (tissue.cells()[c].len(), c));
    for c in order {
        let shift = cell_image(tissue, c);
        let ring: Vec<usize> = topo.ring(c).collect();
        let n = ring.len();
        let mut a = Vec::with_capacity(n);
        let mut b = Vec::with_capacity(n);
        let mut m = Vec::with_capacity(n);
        for &e in &ring {
            let (ia, ib) = pts.column_points(tissue, topo.ring_col[e], add(shift, ring_image(topo, e)));
            a.push(ia);
            b.push(ib);
        }
        for &e in &ring {
            // The face centre is keyed by the junction's first column's image.
            let k = topo.ring_junction[e];
            let side = topo.ring_side[e];
            let own = add(shift, ring_image(topo, e));
            let first = if side == 0 {
                own
            } else {
                let jn = &topo.junctions[k as usize];
                [own[0] - i64::from(jn.image[0]), own[1] - i64::from(jn.image[1])]
            };
            m.push(pts.centre(tissue, k, first));
        }
        connectivity.extend(a.iter().chain(&b).chain(&m).copied());
        offsets.push(connectivity.len());
        types.push(VTK_POLYHEDRON);
        faces.push(2 + 4 * n);
        faces.push(n);
        faces.extend(a.iter().copied());
        faces.push(n);
        faces.extend(b.iter().rev().copied());
        for k in 0..n {
            let (a0, a1, b0, b1) = (a[k], a[(k + 1) % n], b[k], b[(k + 1) % n]);
            // Outward for a counter-clockwise ring: a_{k+1} → a_k → b_k → b_{k+1}, about the centre.
            for [u, v] in [[a1, a0], [a0, b0], [b0, b1], [b1, a1]] {
                faces.extend([3, u, v, m[k]]);
            }
        }
        face_offsets.push(faces.len() as i64);
        let g = measure_cell(tissue, c);
        let apical: Vec<[f64; 2]> = tissue.cell_points(c).map(|p| [p[0], p[1]]).collect();
        let mut row = vec![f64::NAN; CELL_DATA.len()];
        row[column("element")] = 0.0;
        row[column("cell")] = c as f64;
        row[column("sides")] = n as f64;
        row[column("q_a")] = g.apical_shape_index();
        row[column("q_b")] = g.basal_shape_index();
        row[column("apical_area")] = g.apical_area;
        row[column("basal_area")] = g.basal_area;
        row[column("lateral_area")] = g.lateral_area;
        row[column("volume")] = g.volume;
        row[column("inverted")] = f64::from(u8::from(g.apical_area <= 0.0 || g.basal_area <= 0.0));
        row[column("self_overlapping")] = f64::from(u8::from(polygon_self_intersects(&apical)));
        for ((_, w), (_, col)) in energies.unwrap_or(&[]).iter().zip(&mut energy_columns) {
            col.push(w[c]);
        }
        row[column("junction")] = -1.0;
        for (col, v) in data.iter_mut().zip(row) {
            col.push(v);
        }
    }
    // Junction edges, drawn where their first cell draws them.
    let lengths = crate::dynamics::junction_edge_lengths(tissue);
    for (k, jn) in topo.junctions.iter().enumerate() {
        let e = topo.junction_entry[k][0] as usize;
        let first = add(cell_image(tissue, jn.cells[0] as usize), ring_image(topo, e));
        let second = [first[0] + i64::from(jn.image[0]), first[1] + i64::from(jn.image[1])];
        let (a0, b0) = pts.column_points(tissue, jn.cols[0], first);
        let (a1, b1) = pts.column_points(tissue, jn.cols[1], second);
        let [la, lb] = lengths[k];
        for (element, (u, v), l) in [(1.0, (a0, a1), la), (2.0, (b0, b1), lb)] {
            connectivity.extend([u, v]);
            offsets.push(connectivity.len());
            types.push(VTK_LINE);
            face_offsets.push(-1);
            let mut row = vec![f64::NAN; CELL_DATA.len()];
            row[column("element")] = element;
            row[column("cell")] = -1.0;
            row[column("sides")] = -1.0;
            row[column("inverted")] = 0.0;
            row[column("self_overlapping")] = 0.0;
            row[column("junction")] = k as f64;
            row[column("tension")] = tissue.junction_tensions().map_or(f64::NAN, |g| g[k]);
            row[column("length")] = l;
            row[column("length_mean")] = 0.5 * (la + lb);
            for (col, v) in data.iter_mut().zip(row) {
                col.push(v);
            }
            for (_, col) in &mut energy_columns {
                col.push(f64::NAN);
            }
        }
    }
    let n_elements = types.len();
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
    doc.field("box", &[bx.lx, bx.ly]);
    doc.field("h0", &[tissue.h0()]);
    if let Some(t) = time {
        doc.field("TimeValue", &[t]);
    }
    doc.text.push_str("</FieldData>\n");
    let _ = writeln!(doc.text, "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{n_elements}\">", pts.points.len());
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
    doc.array("Int64", "connectivity", 1, Values::I64(&as_i64(&connectivity)));
    doc.array("Int64", "offsets", 1, Values::I64(&as_i64(&offsets)));
    doc.array("UInt8", "types", 1, Values::U8(&types));
    doc.array("Int64", "faces", 1, Values::I64(&as_i64(&faces)));
    doc.array("Int64", "faceoffsets", 1, Values::I64(&face_offsets));
    doc.text.push_str("</Cells>\n<CellData>\n");
    for ((name, _), col) in CELL_DATA.iter().zip(&data) {
        match integer_type(name) {
            Some("UInt8") => doc.array("UInt8", name, 1, Values::U8(&col.iter().map(|&v| v as u8).collect::<Vec<_>>())),
            Some(_) => doc.array("Int64", name, 1, Values::I64(&col.iter().map(|&v| v as i64).collect::<Vec<_>>())),
            None => doc.array("Float64", name, 1, Values::F64(col)),
        }
    }
    for (name, col) in &energy_columns {
        doc.array("Float64", name, 1, Values::F64(col));
    }
    doc.text.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n");
    doc.finish()
}

/// The box image that brings cell `c`'s apical centre into the box, relative to its ring's first
/// entry's stored column.
fn cell_image(t: &Tissue, c: usize) -> [i64; 2] {
    let bx = t.periodic_box();
    let ring: Vec<[f64; 4]> = t.cell_points(c).collect();
    let n = ring.len() as f64;
    let centre = ring.iter().fold([0.0; 2], |s, p| [s[0] + p[0] / n, s[1] + p[1] / n]);
    [-(centre[0] / bx.lx).floor() as i64, -(centre[1] / bx.ly).floor() as i64]
}

fn ring_image(topo: &crate::state::Topology, e: usize) -> [i64; 2] {
    let i = topo.ring_image[e];
    [i64::from(i[0]), i64::from(i[1])]
}

fn add(a: [i64; 2], b: [i64; 2]) -> [i64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

/// An array's values.
enum Values<'a> {
    F64(&'a [f64]),
    I64(&'a [i64]),
    U8(&'a [u8]),
}

impl Values<'_> {
    fn bytes(&self) -> Vec<u8> {
        match self {
            Values::F64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::U8(v) => v.to_vec(),
        }
    }

    fn text(&self, components: usize) -> String {
        let mut s = String::new();
        let items: Vec<String> = match self {
            Values::F64(v) => v.iter().map(|x| x.to_string()).collect(),
            Values::I64(v) => v.iter().map(|x| x.to_string()).collect(),
            Values::U8(v) => v.iter().map(|x| x.to_string()).collect(),
        };
        for (i, v) in items.iter().enumerate() {
            let sep = if i % (6 * components) == 6 * components - 1 { '\n' } else { ' ' };
            let _ = write!(s, "{v}{sep}");
        }
        s
    }
}

/// A `.vtu` being written: the XML, and the appended binary block.
struct Document {
    encoding: Encoding,
    text: String,
    appended: Vec<u8>,
}

/// Bytes per compressed block (VTK's default).
const BLOCK: usize = 32 * 1024;

impl Document {
    fn new(encoding: Encoding) -> Self {
        Self { encoding, text: String::new(), appended: Vec::new() }
    }

    fn array(&mut self, ty: &str, name: &str, components: usize, values: Values<'_>) {
        self.data(ty, name, None, components, &values);
    }

    /// A Float64 field-data array of one tuple.
    fn field(&mut self, name: &str, values: &[f64]) {
        self.data("Float64", name, Some(1), values.len(), &Values::F64(values));
    }

    /// A string array of one value (VTK's `String` type: the bytes, NUL-terminated).
    fn string(&mut self, name: &str, value: &str) {
        let mut bytes = value.as_bytes().to_vec();
        bytes.push(0);
        self.data("String", name, Some(1), 1, &Values::U8(&bytes));
    }

    /// One `DataArray`: inline text, or a reference into the appended block.
    fn data(&mut self, ty: &str, name: &str, tuples: Option<usize>, components: usize, values: &Values<'_>) {
        let _ = write!(self.text, "<DataArray type=\"{ty}\" Name=\"{name}\"");
        // Field data name their tuple count (VTK's reader assumes none otherwise).
        if let Some(n) = tuples {
            let _ = write!(self.text, " NumberOfTuples=\"{n}\"");
        }
        if components > 1 {
            let _ = write!(self.text, " NumberOfComponents=\"{components}\"");
        }
        match self.encoding {
            Encoding::Ascii => {
                let _ = write!(self.text, " format=\"ascii\">\n{}\n</DataArray>\n", values.text(components));
            }
            Encoding::Binary => {
                let _ = writeln!(self.text, " format=\"appended\" offset=\"{}\"/>", self.appended.len());
                self.append(&values.bytes());
            }
        }
    }

    /// Appends one array, zlib-compressed in blocks: header `[blocks, block size, last block's
    /// size, compressed size of each]` (UInt64), then the blocks.
    fn append(&mut self, raw: &[u8]) {
        use std::io::Write as _;
        let blocks: Vec<Vec<u8>> = raw
            .chunks(BLOCK)
            .map(|chunk| {
                let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
                z.write_all(chunk).expect("writing to memory");
                z.finish().expect("writing to memory")
            })
            .collect();
        let last = if raw.is_empty() { 0 } else { raw.len() - (blocks.len() - 1) * BLOCK };
        let mut header = vec![blocks.len() as u64, BLOCK as u64, last as u64];
        header.extend(blocks.iter().map(|b| b.len() as u64));
        for h in header {
            self.appended.extend(h.to_le_bytes());
        }
        for b in blocks {
            self.appended.extend(b);
        }
    }

    fn finish(self) -> Vec<u8> {
        let mut out = self.text.into_bytes();
        if self.encoding == Encoding::Binary {
            out.extend(b"<AppendedData encoding=\"raw\">\n_");
            out.extend(self.appended);
            out.extend(b"\n</AppendedData>\n");
        }
        out.extend(b"</VTKFile>\n");
        out
    }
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
/// every frame so that an interrupted run leaves a valid series. A frame's time (the `.pvd`'s
/// timestep and the file's `TimeValue`) is the simulated time since the run began, the Euler
/// stages' times added up (a FIRE stage takes none: its end frame has the time of the state it
/// started from); each frame's provenance gives its stage, step and the time within the stage.
///
/// As an [`Observer`] of a scene it follows the scene's stages: an attempt of a stage that the
/// stability guard stopped is discarded (its frames are deleted) when the stage restarts at a
/// smaller Δt.
#[derive(Debug)]
pub struct Trajectory {
    dir: std::path::PathBuf,
    every: u64,
    model: Option<crate::scene::ModelSpec>,
    provenance: serde_json::Value,
    frames: Vec<(f64, String)>,
    stage: usize,
    /// Time at which the current stage began, and the current stage's time so far.
    offset: f64,
    stage_time: f64,
    stage_first_frame: usize,
    /// Whether the newest frame shows the current state (nothing moved since).
    current: bool,
    written: u64,
    error: Option<anyhow::Error>,
}

impl Trajectory {
    /// A writer into `dir` (created), a frame every `every` steps (at least 1); each frame with
    /// the per-cell energies of `model` when given.
    pub fn new(
        dir: &std::path::Path,
        every: u64,
        model: Option<crate::scene::ModelSpec>,
        provenance: serde_json::Value,
    ) -> anyhow::Result<Self> {
        if every == 0 {
            anyhow::bail!("every = 0 is out of range: a frame every N >= 1 steps");
        }
        std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("creating {}: {e}", dir.display()))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            every,
            model,
            provenance,
            frames: Vec::new(),
            stage: 0,
            offset: 0.0,
            stage_time: 0.0,
            stage_first_frame: 0,
            current: false,
            written: 0,
            error: None,
        })
    }

    /// Writes a frame of `tissue` at step `step` and time `t` of the current stage.
    pub fn frame(&mut self, tissue: &Tissue, step: u64, t: f64) -> anyhow::Result<()> {
        self.stage_time = t;
        self.write(tissue, serde_json::json!({"stage": self.stage, "step": step, "t": t}))
    }

    fn write(&mut self, tissue: &Tissue, frame: serde_json::Value) -> anyhow::Result<()> {
        let name = format!("frame_{:06}.vtu", self.written);
        let mut prov = self.provenance.clone();
        prov["frame"] = frame;
        let time = self.offset + self.stage_time;
        let energies = match &self.model {
            Some(m) => m.cell_energies(tissue)?,
            None => None,
        };
        let doc = vtu(tissue, energies.as_deref(), &prov, Some(time), Encoding::Binary);
        crate::io_util::write_atomic(&self.dir.join(&name), &doc)?;
        self.written += 1;
        self.frames.push((time, name));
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
        self.stage_time = t;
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
            self.offset += self.stage_time;
        }
        self.stage_time = 0.0;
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
        let lengths = crate::dynamics::junction_edge_lengths(&t);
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

    fn energies(t: &Tissue) -> Option<Vec<(&'static str, Vec<f64>)>> {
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
