"""The 3D apicobasal vertex model of epithelial monolayers, from Python.

Every number is computed by the Rust engine of the ``monolayer`` reproducibility suite, exactly
as its CLI and scenes compute it (same build, same seed, same bits). Arrays are numpy
``float64``; structured results are the dicts the suite writes as JSON (``docs/data.md``).

>>> import monolayer as ml
>>> tissue = ml.Tissue.honeycomb(12, 12, h0=1.5)
>>> model = ml.Model(qa0=3.0)
>>> relaxed = ml.fire(tissue.copy(), model, ftol=1e-8)
>>> abs(float(model.forces(relaxed.tissue).max())) < 1e-8
True

The model and its conventions are in ``docs/model.md`` of the repository, this package in
``docs/python.md``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import Model, Tissue

__all__ = [
    "Tissue",
    "Model",
    "RunResult",
    "T1",
    "euler",
    "fire",
    "run",
    "linear_response",
    "pure_shear",
    "t1_barriers",
    "run_scene",
    "cached_run",
    "scene_key",
    "sweep_scenes",
    "run_sweep",
    "export_vtu",
    "read_table",
    "version",
]

PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class T1:
    """T1 transitions during an Euler stage (a scene stage's ``t1`` table).

    A junction shorter than ``threshold`` (in units of the cell size) is resolved: its columns
    merge into a 4-fold column that splits, ``split`` apart, along the other diagonal once it has
    been 4-fold for ``t4`` time units (docs/model.md §3).
    """

    threshold: float = 0.01
    t4: float = 0.02
    split: float = 0.001

    def to_dict(self) -> Dict[str, float]:
        """The stage's ``t1`` table."""
        return {"threshold": self.threshold, "t4": self.t4, "split": self.split}


@dataclass(frozen=True)
class RunResult:
    """What a run produced: its final tissue and the run's record (the fields of a cached run).

    ``record`` holds ``initial`` and ``shape`` (shape summaries), ``energies`` (reported energy
    per component), ``energy``, ``stages`` (one relaxation report each), ``t1_count``,
    ``four_fold``, ``self_overlapping`` and, after a protocol, ``measurement``.
    """

    tissue: Tissue
    record: Dict[str, Any]
    key: Optional[str] = None
    series: Optional[Dict[str, "np.ndarray[Any, Any]"]] = None
    """With ``series_every``: the stages' observables over time (FIRE stages by iteration), one array per column
    (``stage, step, t, energy, energy_<component>…, max_force, qa_mean, qa_sd, qb_mean, qb_sd,
    rho, topology_changes``; docs/data.md), a row every ``series_every`` steps."""

    @property
    def energy(self) -> float:
        """The reported energy w of the final tissue."""
        return float(self.record["energy"])

    @property
    def energies(self) -> Dict[str, float]:
        """The reported energy per component of the final tissue."""
        return {name: float(w) for name, w in self.record["energies"]}

    @property
    def shape(self) -> Dict[str, Any]:
        """The final tissue's shape summary (q_a, q_b, volume: mean and sd; ρ; side histogram)."""
        return dict(self.record["shape"])

    @property
    def stages(self) -> List[Dict[str, Any]]:
        """One relaxation report per stage (integrator, steps, evaluations, max |F|, Δt used)."""
        return list(self.record["stages"])

    @property
    def t1_count(self) -> int:
        """T1 transitions over all stages."""
        return int(self.record["t1_count"])

    @property
    def measurement(self) -> Optional[Dict[str, Any]]:
        """What the protocol measured (``kind`` names it), or ``None`` without a protocol."""
        m = self.record.get("measurement")
        return None if m is None else dict(m)


def _stage_euler(
    dt: float, time: float, t1: Optional[T1], resolve_four_fold: bool, sigma: float = 0.0, tau: float = 1.0
) -> Dict[str, Any]:
    stage: Dict[str, Any] = {"integrator": {"kind": "euler", "dt": dt, "time": time}}
    if t1 is not None:
        stage["t1"] = t1.to_dict()
        stage["resolve_four_fold"] = resolve_four_fold
    if sigma != 0.0 or tau != 1.0:
        stage["noise"] = {"sigma": sigma, "tau": tau}
    return stage


def _fire(ftol: float, max_steps: int, allow_unconverged: bool = False) -> Dict[str, Any]:
    fire: Dict[str, Any] = {"kind": "fire", "ftol": ftol, "max_steps": max_steps}
    if allow_unconverged:
        fire["allow_unconverged"] = True
    return fire


def _series(text: Optional[str]) -> Optional[Dict[str, "np.ndarray[Any, Any]"]]:
    """The CSV of a time series as one array per column (integers where the column is)."""
    if text is None:
        return None
    lines = text.strip().splitlines()
    names = lines[0].split(",")
    values = np.array([[float(v) for v in line.split(",")] for line in lines[1:]]).reshape(-1, len(names))
    integer = {"stage", "step", "topology_changes"}
    return {n: values[:, k].astype(np.int64) if n in integer else values[:, k] for k, n in enumerate(names)}


def run(
    tissue: Tissue,
    model: Model,
    stages: Sequence[Mapping[str, Any]],
    protocol: Optional[Mapping[str, Any]] = None,
    seed: int = 0,
    series_every: int = 0,
) -> RunResult:
    """Run scene stages, then a scene protocol, on a copy of ``tissue``.

    ``stages`` and ``protocol`` are a scene's ``[[stages]]`` and ``[protocol]`` tables as dicts
    (``docs/scenes.md``); ``seed`` seeds the T1 bookkeeping and the barrier draw. With
    ``series_every`` > 0 the result's ``series`` holds the stages' observables (FIRE: by iteration) every that
    many steps. The tissue passed in is not changed. Raises ``ValueError`` naming the field for
    out-of-range input.
    """
    if series_every < 0:
        raise ValueError(f"series_every = {series_every} is out of range: 0 (none) or a number of steps >= 1")
    end, record, series = _core.run(
        tissue,
        model,
        json.dumps(list(stages)),
        None if protocol is None else json.dumps(dict(protocol)),
        seed,
        series_every,
    )
    return RunResult(end, record, series=_series(series))


def euler(
    tissue: Tissue,
    model: Model,
    dt: float = 1e-3,
    time: float = 100.0,
    t1: Optional[T1] = T1(),
    resolve_four_fold: bool = True,
    seed: int = 0,
    series_every: int = 0,
    sigma: float = 0.0,
    tau: float = 1.0,
) -> RunResult:
    """Overdamped dynamics (explicit Euler, friction 1) for ``time`` at step ``dt``.

    With ``t1`` (the default: the paper's T1 settings) short junctions undergo T1 transitions;
    ``t1=None`` keeps the topology fixed. ``resolve_four_fold`` splits the 4-fold columns still
    pending at the end. ``sigma`` > 0 adds line-tension noise: Ornstein–Uhlenbeck tensions of
    stationary sd ``sigma`` and correlation time ``tau`` on every junction, their energy
    γ (l_a + l_b) acting during the run (``seed`` seeds them and the T1 bookkeeping; the end
    tissue carries its tensions). The step is halved (up to 6 times) if the stability guard
    stops it. With ``series_every`` > 0 the result's ``series`` records the observables every
    that many steps (``energy_line_tension`` too, with noise).
    """
    stage = _stage_euler(dt, time, t1, resolve_four_fold, sigma, tau)
    return run(tissue, model, [stage], seed=seed, series_every=series_every)


def fire(tissue: Tissue, model: Model, ftol: float = 1e-8, max_steps: int = 1_000_000) -> RunResult:
    """Minimise the energy with FIRE at fixed topology until max |F| ≤ ``ftol``.

    Closing junctions are held at a small length (docs/model.md §5); raises ``RuntimeError`` if
    ``max_steps`` run out first.
    """
    return run(tissue, model, [{"integrator": _fire(ftol, max_steps)}])


def linear_response(
    tissue: Tissue, model: Model, ftol: float = 1e-8, max_steps: int = 1_000_000, allow_unconverged: bool = False
) -> Dict[str, Any]:
    """The linear-response shear modulus and zero modes of the tissue's relaxed state.

    The state is relaxed with FIRE first (to ``ftol``) and polished by Newton; returns the
    measurement (``g``, ``g_per_cell``, the zero modes and the relaxation's record; docs/data.md).
    """
    r = run(tissue, model, [], {"kind": "linear_response", "relax": _fire(ftol, max_steps, allow_unconverged)})
    assert r.measurement is not None
    return r.measurement


def pure_shear(
    tissue: Tissue,
    model: Model,
    strains: Sequence[float] = (0.97, 0.985, 1.0, 1.015, 1.03),
    ftol: float = 1e-8,
    max_steps: int = 1_000_000,
) -> Dict[str, Any]:
    """The shear modulus from pure shear ``x → ξx, y → y/ξ`` at each strain ξ (a harmonic fit).

    Every strained state is relaxed with FIRE at fixed topology; returns the measurement (``g``,
    its per-term parts, Δw per strain).
    """
    protocol = {"kind": "pure_shear", "strains": [float(x) for x in strains], "relax": _fire(ftol, max_steps)}
    r = run(tissue, model, [], protocol)
    assert r.measurement is not None
    return r.measurement


def t1_barriers(
    tissue: Tissue, model: Model, junctions: int = 8, seed: int = 1, ftol: float = 1e-8, max_steps: int = 1_000_000
) -> Dict[str, Any]:
    """T1 energy barriers of ``junctions`` junctions drawn with ``seed``.

    Each junction is contracted to zero length and the state relaxed (the barrier δw), then
    resolved; returns the measurement (per junction: δw, w' − w, lengths).
    """
    protocol = {"kind": "t1_barrier", "junctions": junctions, "seed": seed, "relax": _fire(ftol, max_steps)}
    r = run(tissue, model, [], protocol)
    assert r.measurement is not None
    return r.measurement


def _scene_text(scene: Union[str, PathLike]) -> Tuple[str, Optional[str]]:
    """A scene's TOML or JSON and the folder its relative state-file paths start from: the text
    itself (the working directory), or the file a path names (its folder)."""
    if isinstance(scene, str) and ("\n" in scene or scene.lstrip().startswith("{")):
        return scene, None
    path = Path(scene)
    return path.read_text(encoding="utf-8"), os.fspath(path.parent)


def run_scene(scene: Union[str, PathLike], cache: PathLike = "cache", force: bool = False) -> RunResult:
    """Run a scene (TOML text, recognised by its line breaks; JSON text, as a plan line carries
    it; or a path to a TOML file) through the run cache at ``cache``.

    A run the cache holds is served from it (unless ``force``); a new run is stored there, where
    ``monolayer run``, ``figure`` and ``export`` find it. The result's ``key`` is the cache key.
    A ``[tissue] kind = "state"`` path is relative to the scene file's folder (for text: to the
    working directory); the file's SHA-256 joins the key.
    """
    text, base = _scene_text(scene)
    key, record, tissue = _core.run_scene(text, os.fspath(cache), force, base)
    return RunResult(tissue, record, key)


def cached_run(key: str, cache: PathLike = "cache") -> Tuple[str, RunResult]:
    """The cached run of ``key`` (as ``monolayer export --key`` finds it): its scene as TOML, and
    its result."""
    scene, record, tissue = _core.cached_run(key, os.fspath(cache))
    return scene, RunResult(tissue, record, key)


def scene_key(scene: Union[str, PathLike]) -> str:
    """The cache key of a scene (TOML or JSON text, or a path to a TOML file)."""
    text, base = _scene_text(scene)
    return _core.scene_key(text, base)


def sweep_scenes(scene: Union[str, PathLike]) -> List[Tuple[Dict[str, Any], str]]:
    """The scenes a scene with a ``[sweep]`` table stands for (TOML or JSON text, or a path):
    ``(values, scene TOML)`` per point, ``values`` mapping each swept field (``"model.qa0"``) to
    its value, in the sweep's order (axes by field name, the last varying fastest). A scene
    without ``[sweep]`` is one point with no values. Every point is validated first: a bad one
    raises ``ValueError`` naming the point, its values and the field."""
    text, base = _scene_text(scene)
    return [(json.loads(values), toml) for values, toml in _core.sweep_scenes(text, base)]


def run_sweep(scene: Union[str, PathLike], cache: PathLike = "cache", jobs: int = 2, force: bool = False) -> Any:
    """Run every scene of a sweep through the run cache with ``jobs`` threads and return their
    table as a pandas DataFrame: the rows ``monolayer run FILE --table`` writes (columns in
    ``docs/data.md``, *Sweep tables*), the provenance in ``DataFrame.attrs["provenance"]``."""
    text, base = _scene_text(scene)
    return _frame(_core.run_sweep(text, os.fspath(cache), jobs, force, base))


def _frame(text: str) -> Any:
    """A CSV text with a ``#`` provenance header as a DataFrame (the header in ``attrs``)."""
    import io

    import pandas as pd  # type: ignore[import-untyped,unused-ignore]

    header = "\n".join(line[2:] for line in text.splitlines() if line.startswith("# ") or line == "#")
    frame = pd.read_csv(io.StringIO(text), comment="#", dtype={"key": str})
    try:
        frame.attrs["provenance"] = json.loads(header) if header.strip() else {}
    except json.JSONDecodeError:
        frame.attrs["provenance"] = {"text": header}
    return frame


def export_vtu(tissue: Tissue, path: PathLike, model: Optional[Model] = None, ascii: bool = False) -> None:
    """Write the tissue as VTK XML (``.vtu``, as ``monolayer export`` does; ``docs/data.md``):
    shared points, one polyhedron per cell, two lines per junction with its tension and lengths,
    provenance and box as field data; compressed binary unless ``ascii``. Per-cell energies are
    written when a 3D ``model`` is given."""
    _core.export_vtu(tissue, os.fspath(path), model, ascii)


def read_table(path: PathLike) -> Any:
    """A figure table (``figures/*.csv``) as a pandas DataFrame; its ``#`` provenance header is
    returned as ``DataFrame.attrs["provenance"]`` (a dict). Needs pandas."""
    return _frame(Path(path).read_text(encoding="utf-8"))


def version() -> Dict[str, Any]:
    """The engine's provenance: crate version, physics version (a change of bits bumps it) and
    the git revision it was built from."""
    crate, physics, git = _core.version()
    return {"crate": crate, "physics": physics, "git": git}
