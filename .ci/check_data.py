#!/usr/bin/env python3
"""The suite's data as the field's tools read them.

1. `monolayer export` on a disordered tissue, read back with meshio (a reader the suite does not
   own): one polyhedron per cell, each closed and outward (its volume from the faces by the
   divergence theorem equals the `volume` array and the state's cell count), the apical areas
   tile the periodic box, and the per-cell energies sum to what `monolayer energy` reports.
2. Every figure CSV in figures/ and figures/*/ loads with pandas.read_csv(comment="#") into one
   rectangular table (every row as wide as the header, checked with the csv module too).

Usage: check_data.py MONOLAYER_BINARY REPO_ROOT
"""
import csv
import glob
import json
import os
import subprocess
import sys
import tempfile

import meshio
import numpy as np
import pandas as pd


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def polyhedron_volume(points, faces):
    """Volume enclosed by outward polygon faces (fan triangulation, divergence theorem)."""
    v = 0.0
    for f in faces:
        p = points[f]
        for k in range(1, len(f) - 1):
            v += np.dot(p[0], np.cross(p[k], p[k + 1])) / 6.0
    return v


def check_export(exe, tmp):
    state = os.path.join(tmp, "d.json")
    run(exe, "disorder", "--nx", "8", "--ny", "8", "--t", "5", "--seed", "2", "-o", state)
    vtu = os.path.join(tmp, "d.vtu")
    run(exe, "export", state, "--qa0", "3.8", "-o", vtu)
    with open(state) as f:
        st = json.load(f)
    n_cells = len(st["cells"])
    lx, ly = st["box"]
    mesh = meshio.read(vtu)
    blocks = [c for c in mesh.cells if c.type.startswith("polyhedron")]
    cells = [cell for block in blocks for cell in block.data]
    assert len(cells) == n_cells, (len(cells), n_cells)
    volume = np.concatenate([np.ravel(v) for v in mesh.cell_data["volume"]])
    sides = np.concatenate([np.ravel(v) for v in mesh.cell_data["sides"]])
    index = np.concatenate([np.ravel(v) for v in mesh.cell_data["cell"]])
    assert sorted(index) == list(range(n_cells)), "every cell once"
    assert list(sides) == [len(st["cells"][c]) for c in index], "sides against the state's rings"
    for i, faces in enumerate(cells):
        faces = [np.asarray(f) for f in faces]
        assert len(faces) == 2 + 4 * int(sides[i]), (i, len(faces))
        v = polyhedron_volume(mesh.points, faces)
        assert abs(v - volume[i]) < 1e-9, (i, v, volume[i])
    apical = np.concatenate([np.ravel(v) for v in mesh.cell_data["apical_area"]])
    assert abs(apical.sum() - lx * ly) < 1e-9 * lx * ly, (apical.sum(), lx * ly)
    energy = json.loads(run(exe, "energy", state, "--qa0", "3.8", "--json"))
    for term in ["lateral", "perimeter", "volume"]:
        e = np.concatenate([np.ravel(v) for v in mesh.cell_data["energy_" + term]]).sum()
        assert abs(e - energy[term]) < 1e-9 * max(1.0, abs(energy[term])), (term, e, energy[term])
    print(f"export: {n_cells} polyhedra read by meshio {meshio.__version__}; volumes, areas and energies agree")


def check_csvs(root):
    files = sorted(glob.glob(os.path.join(root, "figures", "*.csv")) + glob.glob(os.path.join(root, "figures", "*", "*.csv")))
    assert files, "no figure CSVs"
    for path in files:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
        header, body = rows[0], rows[1:]
        assert len(set(header)) == len(header), (path, "repeated column names")
        bad = [i for i, r in enumerate(body) if len(r) != len(header)]
        assert not bad, (path, f"rows {bad[:5]} are not {len(header)} wide")
        frame = pd.read_csv(path, comment="#")
        assert frame.shape == (len(body), len(header)), (path, frame.shape)
    print(f"csv: {len(files)} figure tables load as rectangular tables (pandas {pd.__version__})")


def main():
    exe, root = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        check_export(exe, tmp)
    check_csvs(root)


if __name__ == "__main__":
    main()
