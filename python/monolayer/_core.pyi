"""Type stubs of the compiled engine ``monolayer._core`` (python/src/)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]

class Tissue:
    """A tissue: the periodic box, vertex columns (apical and basal points) and cells."""

    @staticmethod
    def honeycomb(nx: int, ny: int, h0: float = 1.5, jitter: float = 0.0, seed: int = 0) -> Tissue:
        """A regular honeycomb of ``nx × ny`` cells at height ``h0``, each coordinate perturbed
        uniformly by up to ``jitter`` (drawn with ``seed``)."""
    @staticmethod
    def disorder(
        nx: int,
        ny: int,
        sigma: float = 0.35,
        seed: int = 1,
        time: float = 1000.0,
        dt: float = 1e-3,
        h0: float = 1.5,
        tau: float = 1.0,
        kv: float = 100.0,
    ) -> Tuple[Tissue, Dict[str, Any]]:
        """A disordered tissue from line-tension noise with T1s, and the generation's report."""
    @staticmethod
    def load(path: _Path) -> Tissue:
        """Reads a state file."""
    def save(self, path: _Path, provenance: Optional[str] = None) -> None:
        """Writes the tissue as a state file; ``provenance`` is JSON text stored beside it."""
    @property
    def n_cells(self) -> int:
        """Number of cells."""
    @property
    def n_columns(self) -> int:
        """Number of vertex columns."""
    @property
    def n_junctions(self) -> int:
        """Number of junctions."""
    @property
    def h0(self) -> float:
        """The height h0."""
    @property
    def box_size(self) -> Tuple[float, float]:
        """The periodic box's sides (Lx, Ly)."""
    @property
    def columns(self) -> npt.NDArray[np.float64]:
        """The vertex columns, ``(n_columns, 4)``: x_a, y_a, x_b, y_b (a copy)."""
    def set_columns(self, columns: npt.NDArray[np.float64]) -> None:
        """Replaces the vertex columns (same shape), keeping the topology."""
    @property
    def cells(self) -> List[npt.NDArray[np.uint32]]:
        """Each cell's vertex columns in order around it."""
    @property
    def junction_tensions(self) -> Optional[npt.NDArray[np.float64]]:
        """Each junction's line tension γ, or None."""
    @junction_tensions.setter
    def junction_tensions(self, tensions: Optional[npt.ArrayLike]) -> None: ...
    def junction_lengths(self) -> npt.NDArray[np.float64]:
        """Each junction's apical and basal edge lengths, ``(n_junctions, 2)``."""
    def cell_geometry(self) -> Dict[str, npt.NDArray[Any]]:
        """Per-cell geometry: sides, perimeters, areas, lateral area, volume, q_a, q_b."""
    def shape(self) -> Dict[str, Any]:
        """The shape summary (q_a, q_b, volume: mean and sd; ρ; side histogram; inverted)."""
    def to_json(self) -> str:
        """The tissue as state-file JSON."""
    def copy(self) -> Tissue:
        """An independent copy."""

class Model:
    """Which energy terms act, with their parameters (a scene's ``[model]`` table)."""

    def __init__(
        self,
        qa0: float,
        kp: float = 10.0,
        kv: float = 100.0,
        ape_2d: bool = False,
        small_angle: bool = False,
        qa0_cells: Optional[npt.ArrayLike] = None,
        line_tension: bool = False,
        terms: Optional[Dict[str, Dict[str, float]]] = None,
    ) -> None: ...
    @property
    def terms(self) -> Dict[str, Dict[str, float]]:
        """The optional terms enabled, each with every parameter (defaults filled in)."""
    @property
    def qa0_cells(self) -> Optional[npt.NDArray[np.float64]]:
        """Each cell's own target shape index, if the model has them."""
    @property
    def line_tension(self) -> bool:
        """Whether the junctions' line tensions act."""
    def cell_energies(self, tissue: Tissue) -> Dict[str, npt.NDArray[np.float64]]:
        """The energy of every cell per component (3D model), summing to the component energies."""
    @property
    def qa0(self) -> float:
        """Target apical shape index q_a0."""
    @property
    def kp(self) -> float:
        """Apical perimeter modulus k_p."""
    @property
    def kv(self) -> float:
        """Volume modulus k_V."""
    @property
    def ape_2d(self) -> bool:
        """Whether this is the matched 2D APE model."""
    @property
    def small_angle(self) -> bool:
        """Whether the small-angle repulsion acts."""
    def to_json(self) -> str:
        """The scene ``[model]`` table, as JSON."""
    def components(self, tissue: Tissue) -> List[str]:
        """Names of the reported energy components, in order."""
    def energy(self, tissue: Tissue) -> float:
        """The reported energy w."""
    def energies(self, tissue: Tissue) -> List[Tuple[str, float]]:
        """The reported energy per component."""
    def forces(self, tissue: Tissue) -> npt.NDArray[np.float64]:
        """Forces on every vertex column, ``(n_columns, 4)``."""
    def evaluate(self, tissue: Tissue) -> Tuple[float, List[Tuple[str, float]], npt.NDArray[np.float64]]:
        """Energy, energy per component and forces in one evaluation."""

def run(
    tissue: Tissue, model: Model, stages: str, protocol: Optional[str] = None, seed: int = 0, every: int = 0
) -> Tuple[Tissue, Dict[str, Any], Optional[str]]:
    """Runs JSON scene stages and protocol on a copy of ``tissue``; with ``every`` > 0 also the
    Euler stages' time series as CSV text."""

def run_scene(
    scene: str, cache: _Path, force: bool = False, base: Optional[_Path] = None
) -> Tuple[str, Dict[str, Any], Tissue]:
    """Runs a scene (TOML or JSON text) through the run cache: its key, result and final tissue."""

def cached_run(key: str, cache: _Path) -> Tuple[str, Dict[str, Any], Tissue]:
    """A cached run: its scene as TOML, its result and final tissue."""

def scene_key(scene: str, base: Optional[_Path] = None) -> str:
    """The cache key of a scene (TOML or JSON text)."""

def sweep_scenes(scene: str, base: Optional[_Path] = None) -> List[Tuple[str, str]]:
    """The points of a sweep: (swept values as JSON text, scene as TOML) each."""

def run_sweep(
    scene: str, cache: _Path, jobs: int = 2, force: bool = False, base: Optional[_Path] = None
) -> str:
    """Runs every point of a sweep through the run cache; their table as CSV text."""

def export_vtu(tissue: Tissue, path: _Path, model: Optional[Model] = None, ascii: bool = False) -> None:
    """Writes the tissue as VTK XML."""

def version() -> Tuple[str, int, str]:
    """Crate version, physics version, git revision."""
