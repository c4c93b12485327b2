"""Shared fixtures: the source tree (for params/ and data/), the Ethon."""
import os
import pathlib

import pytest

import kiwidrive as kd

SOURCE = pathlib.Path(os.environ.get(
    "KIWI_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def source():
    """The source tree's root."""
    return SOURCE


@pytest.fixture
def ethon():
    """The built-in MOGI Ethon's parameters."""
    return kd.Params.builtin("ethon")


@pytest.fixture
def ethon_model(ethon):
    """The Ethon's 9-state model."""
    return kd.model(ethon)
