"""Tissues: construction, arrays, geometry, state files and bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import monolayer as ml

# The regular hexagon's shape index, sqrt(8 sqrt(3)).
HEXAGON_Q = math.sqrt(8.0 * math.sqrt(3.0))


def test_honeycomb_counts_and_geometry() -> None:
    t = ml.Tissue.honeycomb(12, 12, h0=1.5)
    assert (t.n_cells, t.n_columns, t.n_junctions) == (144, 288, 432)
    assert t.h0 == 1.5
    lx, ly = t.box_size
    # Unit volume: the box holds 144 cells of apical area 1/h0.
    assert lx * ly == pytest.approx(144 / 1.5, rel=1e-12)
    assert t.columns.shape == (288, 4) and t.columns.dtype == np.float64
    assert all(len(c) == 6 and c.dtype == np.uint32 for c in t.cells)
    g = t.cell_geometry()
    assert set(g) == {
        "sides", "apical_perimeter", "basal_perimeter", "apical_area", "basal_area", "lateral_area", "volume",
        "qa", "qb",
    }
    np.testing.assert_allclose(g["volume"], 1.0, rtol=1e-12)
    np.testing.assert_allclose(g["qa"], HEXAGON_Q, rtol=1e-12)
    assert (g["sides"] == 6).all()
    shape = t.shape()
    assert shape["rho"] == 0.0 and shape["qa"]["mean"] == pytest.approx(HEXAGON_Q, rel=1e-12)
    lengths = t.junction_lengths()
    assert lengths.shape == (432, 2)
    np.testing.assert_allclose(lengths, lengths[0, 0], rtol=1e-12)


def test_arrays_are_copies_and_set_columns_moves_points() -> None:
    t = ml.Tissue.honeycomb(6, 6, h0=1.5)
    cols = t.columns
    cols[:] = 0.0
    assert not np.all(t.columns == 0.0)
    moved = t.columns
    moved[0, 0] += 0.01
    t.set_columns(moved)
    assert t.columns[0, 0] == moved[0, 0]


def test_save_and_load_round_trip_bits(tmp_path: Path, jittered: ml.Tissue) -> None:
    path = tmp_path / "state.json"
    jittered.save(path, provenance=json.dumps({"by": "test"}))
    back = ml.Tissue.load(path)
    assert np.array_equal(back.columns, jittered.columns)
    assert [list(c) for c in back.cells] == [list(c) for c in jittered.cells]
    assert json.loads(path.read_text())["provenance"] == {"by": "test"}
    assert json.loads(jittered.to_json())["cells"] == json.loads(back.to_json())["cells"]


def test_a_state_the_cli_wrote_loads_with_its_bits(tmp_path: Path, cli) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "h.json"
    cli("honeycomb", "--nx", 6, "--ny", 6, "--h0", 1.5, "--jitter", 0.05, "--seed", 3, "-o", path)
    assert np.array_equal(ml.Tissue.load(path).columns, ml.Tissue.honeycomb(6, 6, 1.5, 0.05, 3).columns)


def test_disorder_is_seeded() -> None:
    a, report = ml.Tissue.disorder(6, 6, sigma=0.35, seed=4, time=20.0)
    b, _ = ml.Tissue.disorder(6, 6, sigma=0.35, seed=4, time=20.0)
    c, _ = ml.Tissue.disorder(6, 6, sigma=0.35, seed=5, time=20.0)
    assert np.array_equal(a.columns, b.columns)
    assert not np.array_equal(a.columns, c.columns)
    assert report["t1_count"] >= 0 and "shape" in report
    assert a.n_cells == 36


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: ml.Tissue.honeycomb(0, 6), "nx"),
        (lambda: ml.Tissue.honeycomb(6, 5), "ny"),
        (lambda: ml.Tissue.honeycomb(6, 6, h0=-1.0), "h0"),
        (lambda: ml.Tissue.disorder(6, 6, sigma=-0.1, time=1.0), "sigma"),
        (lambda: ml.Tissue.disorder(6, 6, dt=0.0, time=1.0), "dt"),
    ],
)
def test_bad_input_names_the_field(call, field: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=field):
        call()


def test_set_columns_checks_shape_and_values() -> None:
    t = ml.Tissue.honeycomb(6, 6)
    with pytest.raises(ValueError, match=r"columns has shape"):
        t.set_columns(np.zeros((3, 4)))
    bad = t.columns
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        t.set_columns(bad)


def test_load_errors(tmp_path: Path) -> None:
    with pytest.raises(RuntimeError, match="missing.json"):
        ml.Tissue.load(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    with pytest.raises(ValueError, match="broken.json"):
        ml.Tissue.load(broken)
