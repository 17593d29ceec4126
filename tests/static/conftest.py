"""Fixtures of the static checks (no ROS, no Docker engine needed)."""

from __future__ import annotations

import pathlib

import pytest
import yaml

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    """The repository root."""
    return REPO


@pytest.fixture(scope="session")
def params() -> dict:
    """`/**: ros__parameters:` of the shipped parameter file, as nested dicts."""
    doc = yaml.safe_load((REPO / "config" / "ornithopter.yaml").read_text())
    return doc["/**"]["ros__parameters"]
