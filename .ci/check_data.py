#!/usr/bin/env python3
"""The suite's data as the field's tools read them.

1. `monolayer export` read back with VTK's own reader (the `vtk` package), on a disordered
   tissue and on a 1024-cell one, binary and ASCII: one shared point per vertex column and layer
   plus one lateral face centre per junction (and the periodic images of the columns of cells
   drawn across the box edge, marked `image`), one polyhedron per cell whose VTK volume
   (`vtkPolyhedron.ComputeVolume`) and face-fan divergence volume equal the model's `volume`,
   apical areas tiling the box, per-cell energies summing to `monolayer energy`, two lines per
   junction whose VTK lengths equal `length`, provenance and box in the field data.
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

import numpy as np
import pandas as pd
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def run(*args):
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


def read(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    assert reader.GetErrorCode() == 0, path
    return reader.GetOutput()


def array(data, name):
    return vtk_to_numpy(data.GetArray(name))


def check_file(exe, state, vtu, qa0):
    with open(state) as f:
        st = json.load(f)
    n_cells, n_columns = len(st["cells"]), len(st["columns"])
    lx, ly = st["box"]
    grid = read(vtu)
    pd_, cd, fd = grid.GetPointData(), grid.GetCellData(), grid.GetFieldData()
    column, layer, image = array(pd_, "column"), array(pd_, "layer"), array(pd_, "image")
    own = image == 0
    # One point per column and layer, one face centre per junction, then images.
    n_junctions = int(np.sum((layer == 2) & own))
    assert np.all(own[: 2 * n_columns + n_junctions]) and not np.any(own[2 * n_columns + n_junctions :])
    assert sorted(zip(column[own & (layer == 1)], [1] * n_columns)) == [(c, 1) for c in range(n_columns)]
    assert sorted(column[own & (layer == 0)]) == list(range(n_columns))
    element = array(cd, "element")
    cells = np.where(element == 0)[0]
    lines = np.where(element > 0)[0]
    assert len(cells) == n_cells and len(lines) == 2 * n_junctions
    volume, index, sides = array(cd, "volume"), array(cd, "cell"), array(cd, "sides")
    assert sorted(index[cells]) == list(range(n_cells)), "every cell once"
    assert [int(sides[i]) for i in cells] == [len(st["cells"][int(index[i])]) for i in cells]
    points = vtk_to_numpy(grid.GetPoints().GetData())
    worst = 0.0
    for i in cells:
        cell = grid.GetCell(int(i))
        assert cell.GetNumberOfFaces() == 2 + 4 * int(sides[i])
        v = cell.ComputeVolume()
        worst = max(worst, abs(v - volume[i]))
        fan = 0.0
        for k in range(cell.GetNumberOfFaces()):
            ids = cell.GetFace(k).GetPointIds()
            p = points[[ids.GetId(j) for j in range(ids.GetNumberOfIds())]]
            for j in range(1, len(p) - 1):
                fan += np.dot(p[0], np.cross(p[j], p[j + 1])) / 6.0
        assert abs(fan - volume[i]) < 1e-9, (i, fan, volume[i])
    assert worst < 1e-9, worst
    apical = array(cd, "apical_area")[cells]
    assert abs(apical.sum() - lx * ly) < 1e-9 * lx * ly, (apical.sum(), lx * ly)
    energy = json.loads(run(exe, "energy", state, "--qa0", str(qa0), "--json"))
    for term in ["lateral", "perimeter", "volume"]:
        e = array(cd, "energy_" + term)[cells].sum()
        assert abs(e - energy[term]) < 1e-9 * max(1.0, abs(energy[term])), (term, e, energy[term])
    size = vtk.vtkCellSizeFilter()
    size.SetInputData(grid)
    size.Update()
    sized = size.GetOutput().GetCellData()
    length = array(cd, "length")
    assert np.max(np.abs(array(sized, "Length")[lines] - length[lines])) < 1e-12
    tetra = array(sized, "Volume")[cells] / volume[cells] - 1.0
    prov = json.loads(fd.GetAbstractArray("provenance").GetValue(0))
    assert prov["producer"] == "export"
    assert np.allclose(array(fd, "box").ravel(), [lx, ly])
    images = int(np.sum(~own))
    print(
        f"export {os.path.basename(vtu)}: {n_cells} cells, {grid.GetNumberOfPoints()} points = "
        f"2 x {n_columns} columns + {n_junctions} face centres + {images} images, read by VTK "
        f"{vtk.vtkVersion.GetVTKVersion()}; volumes (ComputeVolume) agree to {worst:.1e}, areas, energies and "
        f"junction lengths agree; vtkCellSizeFilter's tetrahedralised volumes are {100 * tetra.mean():.1f} % "
        f"(worst {100 * tetra.min():.1f} %) off"
    )
    return n_columns, grid.GetNumberOfPoints(), images


def check_export(exe, tmp):
    state = os.path.join(tmp, "d.json")
    run(exe, "disorder", "--nx", "8", "--ny", "8", "--t", "5", "--seed", "2", "-o", state)
    for flags, name in [([], "d.vtu"), (["--ascii"], "d-ascii.vtu")]:
        vtu = os.path.join(tmp, name)
        run(exe, "export", state, "--qa0", "3.8", *flags, "-o", vtu)
        check_file(exe, state, vtu, 3.8)
    big = os.path.join(tmp, "h.json")
    run(exe, "honeycomb", "--nx", "32", "--ny", "32", "--jitter", "0.05", "--seed", "1", "-o", big)
    vtu = os.path.join(tmp, "h.vtu")
    run(exe, "export", big, "--qa0", "3.8", "-o", vtu)
    n_columns, _, _ = check_file(exe, big, vtu, 3.8)
    assert n_columns == 2048, n_columns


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
