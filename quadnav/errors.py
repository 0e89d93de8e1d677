"""The errors quadnav raises on purpose.

``ConfigError`` and ``InputError`` are bad input: the command line prints their message as
one line and exits non-zero. ``StageFailure`` is a pipeline stage that ran and could not do
its job (no path, unreachable goal ...): the runner turns it into a result row with
``status`` and ``message`` and the sweep goes on.
"""

from __future__ import annotations

from typing import Any


class QuadnavError(Exception):
    """Base of every error quadnav raises on purpose."""


class ConfigError(QuadnavError, ValueError):
    """The configuration names something that does not exist or is out of range."""


class InputError(QuadnavError, ValueError):
    """An input file or value (mesh, URDF, pickle, point cloud) is missing or malformed."""


class StageFailure(QuadnavError):
    """A stage ran but could not produce its output.

    ``status`` is one of the result statuses (``invalid_start``, ``invalid_goal``,
    ``no_body_path``, ``no_step_plan``, ``timeout``, ``error``); ``metrics`` carries what the
    stage measured before it gave up (search time, expansions), so the row is still useful.
    """

    def __init__(self, status: str, message: str, **metrics: Any) -> None:
        super().__init__(message)
        self.status = status
        self.message = message
        self.metrics = metrics
