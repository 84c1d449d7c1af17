"""The examples in rhtn.gtpyhop's docstrings run and print what they say."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["rhtn.gtpyhop", "rhtn.gtpyhop.states", "rhtn.gtpyhop.rebel", "rhtn.gtpyhop.loader"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_hold(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
