//! The unstructured grid of a tissue: its shared points, one polyhedron per cell and two lines
//! per junction, with the cell-data rows of each.

use super::{CellEnergies, CELL_DATA};
use crate::geometry::measure_cell;
use crate::observables::polygon_self_intersects;
use crate::state::Tissue;
use std::collections::BTreeMap;

/// VTK's cell type of a general polyhedron.
const VTK_POLYHEDRON: u8 = 42;
/// VTK's cell type of a line.
const VTK_LINE: u8 = 3;

/// Points shared between cells, each created once per (column or junction, box image).
pub(super) struct PointSet {
    pub(super) points: Vec<[f64; 3]>,
    pub(super) column: Vec<i64>,
    pub(super) layer: Vec<u8>,
    pub(super) junction: Vec<i64>,
    pub(super) image: Vec<u8>,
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

/// The elements of a `.vtu`: VTK's cell arrays (`connectivity`, `offsets`, `types`, `faces`,
/// `faceoffsets`), one row of [`CELL_DATA`] per element, and the per-cell energies' columns.
pub(super) struct Grid {
    pub(super) points: PointSet,
    pub(super) connectivity: Vec<usize>,
    pub(super) offsets: Vec<usize>,
    pub(super) types: Vec<u8>,
    pub(super) faces: Vec<usize>,
    pub(super) face_offsets: Vec<i64>,
    /// One column per [`CELL_DATA`] array, one value per element.
    pub(super) data: Vec<Vec<f64>>,
    /// `energy_<component>` and its value per element (NaN on junction edges).
    pub(super) energy_columns: Vec<(String, Vec<f64>)>,
}

/// The index of a [`CELL_DATA`] array.
fn column(name: &str) -> usize {
    CELL_DATA.iter().position(|(n, _)| *n == name).expect("a cell array")
}

impl Grid {
    /// The grid of `tissue`: the cells grouped by side count (then in index order), then the
    /// junction edges in junction order.
    pub(super) fn of(tissue: &Tissue, energies: Option<&CellEnergies>) -> Self {
        let topo = tissue.topology();
        let mut points = PointSet::new(tissue);
        // Every centre of a junction that is its own comes first (in junction order): the face
        // centres are points 2 n_columns .. 2 n_columns + n_junctions, images after them.
        for (k, jn) in topo.junctions.iter().enumerate() {
            let e = topo.junction_entry[k][0] as usize;
            let image = add(cell_image(tissue, jn.cells[0] as usize), ring_image(topo, e));
            points.centre(tissue, k as u32, image);
        }
        let mut grid = Self {
            points,
            connectivity: Vec::new(),
            offsets: Vec::new(),
            types: Vec::new(),
            faces: Vec::new(),
            face_offsets: Vec::new(),
            data: vec![Vec::new(); CELL_DATA.len()],
            energy_columns: energies
                .unwrap_or(&[])
                .iter()
                .map(|(name, _)| (format!("energy_{name}"), Vec::new()))
                .collect(),
        };
        let mut order: Vec<usize> = (0..tissue.n_cells()).collect();
        order.sort_by_key(|&c| (tissue.cells()[c].len(), c));
        for c in order {
            grid.cell(tissue, c, energies);
        }
        grid.junction_edges(tissue);
        grid
    }

    /// Cell `c` as a polyhedron: its apical and basal polygons and each lateral face as four
    /// triangles about the face centre, all oriented outwards.
    fn cell(&mut self, tissue: &Tissue, c: usize, energies: Option<&CellEnergies>) {
        let topo = tissue.topology();
        let shift = cell_image(tissue, c);
        let ring: Vec<usize> = topo.ring(c).collect();
        let n = ring.len();
        let mut a = Vec::with_capacity(n);
        let mut b = Vec::with_capacity(n);
        let mut m = Vec::with_capacity(n);
        for &e in &ring {
            let (ia, ib) = self.points.column_points(tissue, topo.ring_col[e], add(shift, ring_image(topo, e)));
            a.push(ia);
            b.push(ib);
        }
        for &e in &ring {
            // The face centre is keyed by the junction's first column's image.
            let k = topo.ring_junction[e];
            let own = add(shift, ring_image(topo, e));
            let first = if topo.ring_side[e] == 0 {
                own
            } else {
                let jn = &topo.junctions[k as usize];
                [own[0] - i64::from(jn.image[0]), own[1] - i64::from(jn.image[1])]
            };
            m.push(self.points.centre(tissue, k, first));
        }
        self.connectivity.extend(a.iter().chain(&b).chain(&m).copied());
        self.offsets.push(self.connectivity.len());
        self.types.push(VTK_POLYHEDRON);
        let faces = &mut self.faces;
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
        self.face_offsets.push(faces.len() as i64);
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
        row[column("junction")] = -1.0;
        for ((_, w), (_, col)) in energies.unwrap_or(&[]).iter().zip(&mut self.energy_columns) {
            col.push(w[c]);
        }
        for (col, v) in self.data.iter_mut().zip(row) {
            col.push(v);
        }
    }

    /// Every junction's apical and basal edge as lines, drawn where their first cell draws them.
    fn junction_edges(&mut self, tissue: &Tissue) {
        let topo = tissue.topology();
        let lengths = crate::geometry::junction_edge_lengths(tissue);
        for (k, jn) in topo.junctions.iter().enumerate() {
            let e = topo.junction_entry[k][0] as usize;
            let first = add(cell_image(tissue, jn.cells[0] as usize), ring_image(topo, e));
            let second = [first[0] + i64::from(jn.image[0]), first[1] + i64::from(jn.image[1])];
            let (a0, b0) = self.points.column_points(tissue, jn.cols[0], first);
            let (a1, b1) = self.points.column_points(tissue, jn.cols[1], second);
            let [la, lb] = lengths[k];
            for (element, (u, v), l) in [(1.0, (a0, a1), la), (2.0, (b0, b1), lb)] {
                self.connectivity.extend([u, v]);
                self.offsets.push(self.connectivity.len());
                self.types.push(VTK_LINE);
                self.face_offsets.push(-1);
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
                for (col, v) in self.data.iter_mut().zip(row) {
                    col.push(v);
                }
                for (_, col) in &mut self.energy_columns {
                    col.push(f64::NAN);
                }
            }
        }
    }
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
