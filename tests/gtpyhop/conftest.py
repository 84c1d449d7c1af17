"""Fixtures for rhtn.gtpyhop: each test gets its own current domain and quiet planning."""

from __future__ import annotations

import pytest

import rhtn.gtpyhop as gtpyhop
from rhtn.gtpyhop import api


@pytest.fixture(autouse=True)
def _isolated_gtpyhop_settings():
    """Put the current domain, verbosity and goal verification back after each test."""
    current = api._current.domain, api._current.chosen, api._last_chosen[0]
    settings = api._settings.verbose, api._settings.verify_goals
    api._settings.verbose = 0
    yield
    api._current.domain, api._current.chosen, api._last_chosen[0] = current
    api._settings.verbose, api._settings.verify_goals = settings


@pytest.fixture
def domain(request) -> gtpyhop.Domain:
    """A new, empty, current GTPyhop domain named after the test."""
    return gtpyhop.Domain(request.node.name)
