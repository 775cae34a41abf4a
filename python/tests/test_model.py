"""Models: energies and forces against the CLI, finite differences and exact results."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import monolayer as ml


def test_energy_and_forces_equal_the_cli_bit_for_bit(tmp_path: Path, cli, jittered: ml.Tissue) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "h.json"
    jittered.save(path)
    out = json.loads(cli("energy", path, "--qa0", 3.9, "--kp", 12, "--kv", 90, "--json"))
    model = ml.Model(qa0=3.9, kp=12.0, kv=90.0)
    w, parts, forces = model.evaluate(jittered)
    assert w == out["total"]
    assert dict(parts) == {k: out[k] for k in ("lateral", "perimeter", "volume")}
    assert np.array_equal(forces, np.array(out["forces"]))
    assert model.energy(jittered) == w and np.array_equal(model.forces(jittered), forces)
    assert model.components(jittered) == ["lateral", "perimeter", "volume"]


def test_forces_are_minus_the_gradient(jittered: ml.Tissue) -> None:
    """Central differences of the energy against the analytic forces, on 12 coordinates (every
    term's gradient is checked in the Rust suite; this checks the arrays' layout and sign)."""
    for model in (ml.Model(qa0=3.9), ml.Model(qa0=3.9, ape_2d=True)):
        check_forces(model, jittered, np.random.default_rng(7))


def check_forces(model: ml.Model, tissue: ml.Tissue, rng: "np.random.Generator") -> None:
    """The model's forces on 12 random coordinates against central differences of its energy
    (the 2D model's basal coordinates carry no energy and are skipped)."""
    forces = model.forces(tissue)
    h = 1e-6
    cols = tissue.columns
    for i, k in zip(rng.integers(0, tissue.n_columns, 12), rng.integers(0, 4, 12)):
        if model.ape_2d and k >= 2:
            continue
        probe = tissue.copy()
        plus, minus = cols.copy(), cols.copy()
        plus[i, k] += h
        minus[i, k] -= h
        probe.set_columns(plus)
        wp = model.energy(probe)
        probe.set_columns(minus)
        wm = model.energy(probe)
        assert -(wp - wm) / (2 * h) == pytest.approx(forces[i, k], rel=1e-6, abs=1e-6)


def test_the_regular_honeycomb_is_an_equilibrium() -> None:
    t = ml.Tissue.honeycomb(12, 12, h0=1.5)
    for model in (ml.Model(qa0=3.0), ml.Model(qa0=3.9), ml.Model(qa0=3.95, ape_2d=True)):
        assert np.abs(model.forces(t)).max() < 1e-12


def test_prism_energy_is_the_2d_ape_energy_plus_c(jittered: ml.Tissue) -> None:
    """Paper Eq. 3: on right prisms the 3D energy is w_APE + C, C = N k_p (p_a0² − p0'²)."""
    prism = jittered.copy()
    cols = prism.columns
    cols[:, 2:] = cols[:, :2]
    prism.set_columns(cols)
    kp, kv, qa0, h0 = 10.0, 100.0, 3.9, prism.h0
    pa0 = qa0 / math.sqrt(h0)
    p0 = pa0 - h0 / (4 * kp)
    c = prism.n_cells * kp * (pa0**2 - p0**2)
    w3 = ml.Model(qa0=qa0, kp=kp, kv=kv).energy(prism)
    w2 = ml.Model(qa0=qa0, kp=kp, kv=kv, ape_2d=True).energy(prism)
    assert w3 == pytest.approx(w2 + c, rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"qa0": -1.0}, "qa0"),
        ({"qa0": 1e308}, "qa0"),
        ({"qa0": 3.9, "kp": 1e308}, "kp"),
        ({"qa0": 3.9, "kv": float("nan")}, "kv"),
        ({"qa0": 3.9, "kp": 0.0, "ape_2d": True}, "kp"),
    ],
)
def test_bad_parameters_name_the_field(kwargs, field: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=field):
        ml.Model(**kwargs)


def test_a_model_follows_the_tissue_height() -> None:
    """The built terms are reused per height and rebuilt for another one."""
    model = ml.Model(qa0=3.9)
    low, high = ml.Tissue.honeycomb(6, 6, h0=1.0), ml.Tissue.honeycomb(6, 6, h0=2.0)
    w_low, w_high = model.energy(low), model.energy(high)
    assert model.energy(low) == w_low and model.energy(high) == w_high and w_low != w_high
    assert ml.Model(qa0=3.9).energy(high) == w_high


def test_a_mixed_tissue_with_line_tensions(jittered: ml.Tissue) -> None:
    """Each cell its own q_a0 and each junction its own γ: the uniform case equals the scalar
    model, the forces are minus the gradient, the per-cell energies sum to the components, and
    arrays of the wrong length name the field."""
    n = jittered.n_cells
    uniform = ml.Model(qa0=3.9, qa0_cells=np.full(n, 3.9))
    assert uniform.energy(jittered) == pytest.approx(ml.Model(qa0=3.9).energy(jittered), rel=1e-13)
    assert np.allclose(uniform.forces(jittered), ml.Model(qa0=3.9).forces(jittered), rtol=0, atol=1e-11)
    tissue = jittered.copy()
    rng = np.random.default_rng(3)
    tissue.junction_tensions = rng.normal(0.0, 0.3, len(tissue.junction_lengths()))
    assert tissue.junction_tensions is not None
    mixed = ml.Model(qa0=3.7, qa0_cells=np.where(np.arange(n) % 2 == 0, 3.6, 4.0), line_tension=True)
    parts = dict(mixed.energies(tissue))
    assert parts["line_tension"] == pytest.approx(
        float(np.sum(tissue.junction_tensions * tissue.junction_lengths().sum(axis=1))), rel=1e-12
    )
    per_cell = mixed.cell_energies(tissue)
    assert set(per_cell) == {"lateral", "perimeter", "volume", "line_tension"}
    for name, w in per_cell.items():
        assert len(w) == n and float(w.sum()) == pytest.approx(parts[name], rel=1e-10, abs=1e-12), name
    check_forces(mixed, tissue, rng)
    # FIRE relaxes the mixed tissue (its force projected on the closing edges it holds: negative
    # tensions close junctions), the scene's [model] carrying the arrays.
    relaxed = ml.fire(tissue, mixed, ftol=1e-8)
    assert relaxed.stages[-1]["max_force"] <= 1e-8
    assert json.loads(mixed.to_json())["qa0_cells"][:2] == [3.6, 4.0]
    with pytest.raises(ValueError, match="model.qa0_cells"):
        ml.Model(qa0=3.9, qa0_cells=np.full(n - 1, 3.9)).energy(jittered)
    with pytest.raises(ValueError, match="model.qa0_cells"):
        ml.Model(qa0=3.9, qa0_cells=np.full(n, -1.0))
    with pytest.raises(ValueError, match="junction_tensions"):
        tissue.junction_tensions = np.zeros(3)


def test_an_optional_term_by_name(tmp_path: Path, cli, jittered: ml.Tissue) -> None:  # type: ignore[no-untyped-def]
    """The basal perimeter term enabled by name: its energy is Σ k_pb (p_b − q_b0/√h0)² of the
    tissue's geometry, equal to the CLI's ``energy --term`` bit for bit, its forces minus the
    gradient, its per-cell energies summing to it; defaults are filled in and bad values name
    the field."""
    model = ml.Model(qa0=3.9, terms={"basal_perimeter": {"qb0": 3.6}})
    assert model.terms == {"basal_perimeter": {"kpb": 10.0, "qb0": 3.6}}
    parts = dict(model.energies(jittered))
    p_b = jittered.cell_geometry()["basal_perimeter"]
    expected = float(np.sum(10.0 * (p_b - 3.6 / math.sqrt(jittered.h0)) ** 2))
    assert parts["basal_perimeter"] == pytest.approx(expected, rel=1e-12)
    per_cell = model.cell_energies(jittered)
    assert float(per_cell["basal_perimeter"].sum()) == pytest.approx(expected, rel=1e-12)
    check_forces(model, jittered, np.random.default_rng(11))
    path = tmp_path / "t.json"
    jittered.save(path)
    out = json.loads(cli("energy", path, "--qa0", 3.9, "--term", "basal_perimeter:qb0=3.6", "--json"))
    assert out["basal_perimeter"] == parts["basal_perimeter"] and out["total"] == model.energy(jittered)
    with pytest.raises(ValueError, match="model.terms.basal_perimeter.qb0"):
        ml.Model(qa0=3.9, terms={"basal_perimeter": {"kpb": 1.0}})
    with pytest.raises(ValueError, match="model.terms.basal_tension"):
        ml.Model(qa0=3.9, terms={"basal_tension": {}})
