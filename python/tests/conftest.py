"""Shared fixtures: the reference data next to the checkout and the comparison tolerances.

The data lives in ``../shared`` relative to the repository root (the checkout's parent
directory), as the Rust tests find it (``CARGO_MANIFEST_DIR/../../../shared``).
"""

import json
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SHARED = REPO.parent / "shared"
ROBOTS = SHARED / "robots"
REFERENCE = SHARED / "reference"

# The references' suggested tolerance (reference/README.md): 1e-9 * max(1, |ref|) per entry.
TOL = 1e-9


def assert_close(got, ref, what):
    """Every entry within TOL * max(1, |ref|)."""
    got = np.asarray(got)
    ref = np.asarray(ref, dtype=float)
    assert got.shape == ref.shape, f"{what}: shape {got.shape} != {ref.shape}"
    err = np.abs(got - ref) / np.maximum(1.0, np.abs(ref))
    assert err.max(initial=0.0) <= TOL, f"{what}: scaled error {err.max():.3e}"


def assert_close_to_max(got, ref, what):
    """Every entry within TOL * max(1, max |ref|): for M^-1 and the forward-dynamics
    derivatives, whose entries span orders of magnitude (reference/README.md)."""
    got = np.asarray(got)
    ref = np.asarray(ref, dtype=float)
    assert got.shape == ref.shape, f"{what}: shape {got.shape} != {ref.shape}"
    scale = max(1.0, float(np.abs(ref).max(initial=0.0)))
    err = np.abs(got - ref).max(initial=0.0) / scale
    assert err <= TOL, f"{what}: error {err:.3e} relative to the largest entry"


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture(scope="session")
def puma_vectors():
    return load_json(REFERENCE / "puma560_vectors.json")


@pytest.fixture(scope="session")
def puma_model_file():
    return load_json(REFERENCE / "puma560_rtb_model.json")


def arm_points(robot):
    """The Pinocchio points of ``robots/<robot>_points.json``."""
    return load_json(ROBOTS / f"{robot}_points.json")
