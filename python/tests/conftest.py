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


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    """In a library built without SLICOT (-DKIWI_SLICOT=OFF), a test whose
    call the library refuses as unavailable is skipped, not failed: the
    refusal is that build's documented answer (test_errors.py checks it).
    With SLICOT nothing is skipped."""
    outcome = yield
    if kd.HAS_SLICOT or outcome.excinfo is None:
        return
    if issubclass(outcome.excinfo[0], kd.UnavailableError):
        pytest.skip("needs SLICOT (built with -DKIWI_SLICOT=OFF)")
