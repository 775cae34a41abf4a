"""Shared fixtures: the CLI binary the bindings are compared with, and small tissues."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Any, Callable

import pytest

import monolayer as ml

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli() -> Callable[..., str]:
    """Runs the `monolayer` CLI (``$MONOLAYER_BIN``, else the repository's release build) and
    returns its stdout; the comparisons need it, so a missing binary is an error, not a skip."""
    exe = Path(os.environ.get("MONOLAYER_BIN", REPO / "target" / "release" / "monolayer"))
    if not exe.is_file():
        raise FileNotFoundError(f"{exe}: build the CLI first (cargo build --release) or set MONOLAYER_BIN")

    def call(*args: Any) -> str:
        return subprocess.run([str(exe), *map(str, args)], check=True, capture_output=True, text=True).stdout

    return call


@pytest.fixture()
def jittered() -> ml.Tissue:
    """A perturbed 6 × 6 honeycomb at the paper's h0 = 1.5."""
    return ml.Tissue.honeycomb(6, 6, h0=1.5, jitter=0.05, seed=3)
