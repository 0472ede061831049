"""Shared fixtures for the uph test suite.

Keep fixtures here small and clearly named; add new ones below the existing ones.
"""

from __future__ import annotations

import pytest

import uph.params


@pytest.fixture(scope="session")
def paper_params() -> uph.params.Params:
    """The shipped ``paper`` parameter set (immutable, so one load serves the session)."""
    return uph.params.load("paper")


@pytest.fixture(scope="session")
def physical_params() -> uph.params.Params:
    """The shipped ``physical`` parameter set (immutable, so one load serves the session)."""
    return uph.params.load("physical")
