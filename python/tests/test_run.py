"""Relaxation, protocols, scenes and the run cache, against the CLI and exact results."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import monolayer as ml

SCENE = """
seed = 2

[tissue]
kind = "honeycomb"
nx = 6
ny = 6
h0 = 1.5
jitter = 0.05
seed = 3

[model]
qa0 = 3.9

[[stages]]
integrator = { kind = "euler", dt = 0.001, time = 2.0 }
t1 = { threshold = 0.01, t4 = 0.02, split = 0.001 }

[[stages]]
integrator = { kind = "fire", ftol = 1e-8 }
"""


def test_fire_reaches_its_tolerance_and_leaves_the_input(jittered: ml.Tissue) -> None:
    before = jittered.columns
    model = ml.Model(qa0=3.9)
    r = ml.fire(jittered, model, ftol=1e-9)
    assert np.array_equal(jittered.columns, before)
    assert np.abs(model.forces(r.tissue)).max() <= 1e-9 * np.sqrt(2) + 1e-15
    assert r.energy == model.energy(r.tissue) and r.energy < model.energy(jittered)
    assert r.stages[0]["integrator"] == "fire" and r.stages[0]["max_force"] <= 1e-9


def test_fire_out_of_steps_raises(jittered: ml.Tissue) -> None:
    with pytest.raises(RuntimeError, match="above the tolerance"):
        ml.fire(jittered, ml.Model(qa0=3.9), ftol=1e-12, max_steps=5)


def test_euler_is_seeded_and_does_t1s() -> None:
    tissue, _ = ml.Tissue.disorder(6, 6, sigma=0.35, seed=2, time=20.0)
    model = ml.Model(qa0=3.95)
    a = ml.euler(tissue, model, dt=1e-3, time=5.0, seed=1)
    b = ml.euler(tissue, model, dt=1e-3, time=5.0, seed=1)
    frozen = ml.euler(tissue, model, dt=1e-3, time=5.0, t1=None)
    assert np.array_equal(a.tissue.columns, b.tissue.columns)
    assert frozen.t1_count == 0
    assert a.stages[0]["integrator"] == "euler"


def test_a_scene_from_python_equals_the_cli_run(tmp_path: Path, cli) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "scene.toml"
    path.write_text(SCENE)
    cache = tmp_path / "cache"
    py = ml.run_scene(SCENE, cache=cache)
    assert py.key == ml.scene_key(path) == ml.scene_key(SCENE)
    out = json.loads(cli("run", path, "--cache", tmp_path / "cli-cache", "--json"))
    assert out["key"] == py.key and out["energy"] == py.energy and out["t1_count"] == py.t1_count
    assert out["shape"] == py.shape
    # Served from the cache the second time, the same record.
    again = ml.run_scene(path, cache=cache)
    assert again.record == py.record
    scene, cached = ml.cached_run(py.key, cache=cache)
    assert cached.record == py.record and "honeycomb" in scene
    # The same stages run on the same tissue from Python: the same bits.
    start = ml.Tissue.honeycomb(6, 6, 1.5, 0.05, 3)
    stages = [
        {"integrator": {"kind": "euler", "dt": 0.001, "time": 2.0}, "t1": ml.T1().to_dict()},
        {"integrator": {"kind": "fire", "ftol": 1e-8}},
    ]
    direct = ml.run(start, ml.Model(qa0=3.9), stages, seed=2)
    assert direct.energy == py.energy and np.array_equal(direct.tissue.columns, py.tissue.columns)


def test_linear_response_agrees_with_pure_shear() -> None:
    """The ordered tissue's G from the Hessian and from a harmonic fit of pure shear."""
    tissue = ml.Tissue.honeycomb(6, 6, h0=1.5)
    model = ml.Model(qa0=3.6)
    lr = ml.linear_response(tissue, model)
    shear = ml.pure_shear(tissue, model, strains=(0.995, 0.9975, 1.0, 1.0025, 1.005))
    assert lr["kind"] == "linear_response" and shear["kind"] == "pure_shear"
    g, fit = lr["response"]["g"], shear["fit"]
    assert g > 0 and lr["response"]["zero_modes"] is not None
    # Within three standard errors of the fit (the fit's strains are finite, the Hessian's not).
    assert abs(g - fit["g"]) <= 3 * fit["se_g"]


def test_t1_barriers_measure_the_junctions_asked() -> None:
    tissue = ml.Tissue.honeycomb(6, 6, h0=1.5, jitter=0.02, seed=1)
    m = ml.t1_barriers(tissue, ml.Model(qa0=3.8), junctions=3, seed=4)
    assert m["kind"] == "t1_barrier" and len(m["junctions"]) == 3
    assert all(j["refused"] is None and j["dw4"] > 0 for j in m["junctions"])


@pytest.mark.parametrize(
    "stages, protocol, field",
    [
        ([{"integrator": {"kind": "euler", "dt": -1.0, "time": 1.0}}], None, "dt"),
        (
            [{"integrator": {"kind": "euler", "dt": 1e-3, "time": 1.0}, "t1": {"threshold": 2.0, "t4": 0.02, "split": 0.001}}],
            None,
            "threshold",
        ),
        ([], None, "stages"),
        ([], {"kind": "pure_shear", "strains": [1.0], "relax": {"kind": "fire", "ftol": 1e-8}}, "strains"),
        ([{"integrator": {"kind": "leapfrog"}}], None, "stages"),
    ],
)
def test_bad_stages_name_the_field(stages, protocol, field: str, jittered: ml.Tissue) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=field):
        ml.run(jittered, ml.Model(qa0=3.9), stages, protocol)


def test_bad_scene_text_names_the_field(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="qa0"):
        ml.run_scene(SCENE.replace("qa0 = 3.9", "qa0 = -3.9"), cache=tmp_path / "cache")


def test_export_vtu(tmp_path: Path, jittered: ml.Tissue) -> None:
    """The export as VTK reads it: shared points, the model's volumes, binary and ASCII alike."""
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    volumes = []
    for ascii in (False, True):
        path = tmp_path / f"t{ascii}.vtu"
        ml.export_vtu(jittered, path, ml.Model(qa0=3.9), ascii=ascii)
        assert path.read_bytes().startswith(b"<?xml")
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(str(path))
        reader.Update()
        grid = reader.GetOutput()
        cd = grid.GetCellData()
        element = vtk_to_numpy(cd.GetArray("element"))
        assert int((element == 0).sum()) == 36 and int((element > 0).sum()) == 2 * 108
        own = vtk_to_numpy(grid.GetPointData().GetArray("image")) == 0
        assert int(own.sum()) == 2 * len(jittered.columns) + 108
        cells = np.where(element == 0)[0]
        v = np.array([grid.GetCell(int(i)).ComputeVolume() for i in cells])
        model = vtk_to_numpy(cd.GetArray("volume"))[cells]
        assert np.max(np.abs(v - model)) < 1e-12
        volumes.append(model)
    assert np.array_equal(volumes[0], volumes[1])
    with pytest.raises(ValueError, match=r"\.vtu"):
        ml.export_vtu(jittered, tmp_path / "t.txt")


def test_read_table_keeps_the_provenance() -> None:
    pd = pytest.importorskip("pandas")
    root = Path(__file__).resolve().parents[2]
    frame = ml.read_table(root / "figures" / "fig2.csv")
    assert isinstance(frame, pd.DataFrame) and len(frame) > 0
    assert frame.attrs["provenance"]["producer"] == "fig2"


def test_version_names_the_build() -> None:
    v = ml.version()
    assert v["crate"] == "0.1.0" and v["physics"] >= 1 and v["git"]


def test_a_scene_from_ones_own_tissue(tmp_path: Path, cli) -> None:  # type: ignore[no-untyped-def]
    """A `kind = "state"` scene: the path relative to the scene file, the file's SHA-256 in the key;
    the same run from Python and from the CLI."""
    (tmp_path / "tissues").mkdir()
    start = ml.euler(ml.Tissue.honeycomb(6, 6, h0=1.5, jitter=0.05, seed=8), ml.Model(qa0=3.8), time=1.0).tissue
    start.save(tmp_path / "tissues" / "mine.json")
    scene = tmp_path / "scene.toml"
    scene.write_text(
        '[tissue]\nkind = "state"\npath = "tissues/mine.json"\n\n[model]\nqa0 = 3.9\n\n'
        '[[stages]]\nintegrator = { kind = "fire", ftol = 1e-8 }\n'
    )
    py = ml.run_scene(scene, cache=tmp_path / "cache")
    out = json.loads(cli("run", scene, "--cache", tmp_path / "cli-cache", "--json"))
    assert out["key"] == py.key and out["energy"] == py.energy
    direct = ml.fire(start, ml.Model(qa0=3.9), ftol=1e-8)
    assert np.array_equal(direct.tissue.columns, py.tissue.columns)
    # Another tissue in the same file: another key.
    ml.Tissue.honeycomb(6, 6, h0=1.5).save(tmp_path / "tissues" / "mine.json")
    assert ml.scene_key(scene) != py.key
    with pytest.raises(ValueError, match="tissue.path"):
        ml.scene_key(scene.read_text().replace("mine.json", "none.json"))


def test_euler_with_t1s_equals_the_cli_relax(tmp_path: Path, cli) -> None:  # type: ignore[no-untyped-def]
    """`monolayer relax --t1` and `euler` from Python: the same T1 dynamics, the same bits."""
    # A young disordered tissue (t_d = 2) at 3.95: junctions still shrink through T1s.
    tissue, _ = ml.Tissue.disorder(6, 6, sigma=0.35, seed=2, time=2.0)
    tissue.save(tmp_path / "d.json")
    out = json.loads(
        cli("relax", tmp_path / "d.json", "--qa0", 3.95, "--t", 10, "--t1", "--seed", 4, "-o", tmp_path / "r.json", "--json")
    )
    py = ml.euler(tissue, ml.Model(qa0=3.95), dt=1e-3, time=10.0, seed=4)
    assert out["t1_count"] == py.t1_count >= 1
    assert np.array_equal(ml.Tissue.load(tmp_path / "r.json").columns, py.tissue.columns)


def test_a_time_series_from_python_equals_the_cli_series(tmp_path: Path, cli) -> None:  # type: ignore[no-untyped-def]
    """`euler(..., series_every=N)` and `monolayer run --series FILE --every N`: the same rows."""
    tissue, _ = ml.Tissue.disorder(6, 6, sigma=0.35, seed=2, time=2.0)
    tissue.save(tmp_path / "d.json")
    scene = tmp_path / "scene.toml"
    scene.write_text(
        'seed = 4\n\n[tissue]\nkind = "state"\npath = "d.json"\n\n[model]\nqa0 = 3.95\n\n'
        '[[stages]]\nintegrator = { kind = "euler", dt = 0.001, time = 10.0 }\n'
        "t1 = { threshold = 0.01, t4 = 0.02, split = 0.001 }\nresolve_four_fold = true\n"
    )
    cli("run", scene, "--cache", tmp_path / "cache", "--series", tmp_path / "s.csv", "--every", 2000)
    py = ml.euler(tissue, ml.Model(qa0=3.95), dt=1e-3, time=10.0, seed=4, series_every=2000)
    assert py.series is not None
    lines = [l for l in (tmp_path / "s.csv").read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    assert list(py.series) == header
    cli_rows = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    assert np.array_equal(np.column_stack([py.series[c] for c in header]).astype(float), cli_rows)
    assert list(py.series["step"]) == [0, 2000, 4000, 6000, 8000, 10000]
    assert py.series["topology_changes"][-1] >= 2 * py.t1_count >= 2
    with pytest.raises(ValueError, match="series_every"):
        ml.euler(tissue, ml.Model(qa0=3.95), series_every=-1)


SWEEP = """
[tissue]
kind = "honeycomb"
nx = 4
ny = 4
h0 = 1.5
jitter = 0.05

[model]
qa0 = 3.7

[[stages]]
integrator = { kind = "fire", ftol = 1e-8 }

[sweep]
model.qa0 = [3.7, 3.9]
tissue.seed = [1, 2, 3]
"""


def test_a_sweep_from_python_equals_the_cli_table(tmp_path: Path, cli) -> None:  # type: ignore[no-untyped-def]
    """A 2-field sweep over 3 seeds: `run_sweep` and `monolayer run FILE --table` give the same
    table, each row the run of the scene `sweep_scenes` names for it."""
    (tmp_path / "sweep.toml").write_text(SWEEP)
    cli("run", tmp_path / "sweep.toml", "--cache", tmp_path / "cli-cache", "--table", tmp_path / "t.csv")
    from_cli = ml.read_table(tmp_path / "t.csv")
    py = ml.run_sweep(tmp_path / "sweep.toml", cache=tmp_path / "cache")
    assert py.equals(from_cli)
    assert list(py["model.qa0"]) == [3.7, 3.7, 3.7, 3.9, 3.9, 3.9]
    assert list(py["tissue.seed"]) == [1, 2, 3, 1, 2, 3]
    points = ml.sweep_scenes(SWEEP)
    assert [v for v, _ in points][4] == {"model.qa0": 3.9, "tissue.seed": 2}
    for (_, scene), key, energy in zip(points, py["key"], py["energy"]):
        one = ml.run_scene(scene, cache=tmp_path / "cache")
        assert one.key == key and one.energy == energy
    assert py.attrs["provenance"]["producer"] == "python run_sweep"
    with pytest.raises(ValueError, match=r"sweep point 3 \(model.qa0 = -1, tissue.seed = 1\): model.qa0 = -1 is out of range"):
        ml.sweep_scenes(SWEEP.replace("[3.7, 3.9]", "[3.7, -1.0]"))
    with pytest.raises(ValueError, match="sweep.model.qa0 = 3.9"):
        ml.sweep_scenes(SWEEP.replace("[3.7, 3.9]", "3.9"))


def test_euler_with_noise_equals_the_cli_relax_and_the_disorder_generation(tmp_path: Path, cli) -> None:  # type: ignore[no-untyped-def]
    """Line-tension noise with T1s: `euler(..., sigma=…)`, `monolayer relax --t1 --sigma` and,
    from the regular honeycomb with k_p = 0, the disorder generation give the same bits."""
    start = ml.Tissue.honeycomb(6, 6, h0=1.5)
    start.save(tmp_path / "h.json")
    model = ml.Model(qa0=3.0, kp=0.0)
    py = ml.euler(start, model, time=3.0, seed=7, sigma=0.35, series_every=1000)
    generated, _ = ml.Tissue.disorder(6, 6, sigma=0.35, seed=7, time=3.0)
    assert np.array_equal(py.tissue.columns, generated.columns)
    out = json.loads(
        cli("relax", tmp_path / "h.json", "--kp", 0, "--qa0", 3.0, "--t", 3, "--t1", "--sigma", 0.35,
            "--seed", 7, "-o", tmp_path / "r.json", "--json")
    )
    assert out["t1_count"] == py.t1_count > 0
    assert np.array_equal(ml.Tissue.load(tmp_path / "r.json").columns, py.tissue.columns)
    assert py.series is not None and py.series["energy_line_tension"][-1] != 0.0
    with pytest.raises(ValueError, match="noise.sigma = -1"):
        ml.euler(start, model, sigma=-1.0)


def test_a_fire_stage_records_its_iterations(jittered: ml.Tissue) -> None:
    """`series_every` follows FIRE stages by iteration (FIRE's own time in `t`); the run's end is
    the one without a series."""
    stage = {"integrator": {"kind": "fire", "ftol": 1e-8}}
    recorded = ml.run(jittered, ml.Model(qa0=3.9), [stage], series_every=50)
    assert recorded.series is not None
    steps = recorded.series["step"]
    assert steps[0] == 0 and np.all(np.diff(steps) == 50)
    assert np.all(recorded.series["stage"] == 0)
    assert recorded.energy == ml.run(jittered, ml.Model(qa0=3.9), [stage]).energy
