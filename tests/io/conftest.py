"""Fixtures for the io tests: synthetic run states (see ``synthetic.py``)."""

from __future__ import annotations

import pytest

from tests.io.synthetic import make_state


@pytest.fixture
def full_state():
    return make_state()
