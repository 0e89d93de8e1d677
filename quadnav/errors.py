"""The errors quadnav raises on purpose.

``ConfigError`` and ``InputError`` are bad input: the command line prints their message as
one line and exits non-zero. ``StageFailure`` is a pipeline stage that ran and could not do
its job (no path, unreachable goal ...): the runner turns it into a result row with
``status`` and ``message`` and the sweep goes on.
"""

from __future__ import annotations

import re
from typing import Any


class QuadnavError(Exception):
    """Base of every error quadnav raises on purpose."""


class ConfigError(QuadnavError, ValueError):
    """The configuration names something that does not exist or is out of range."""


class InputError(QuadnavError, ValueError):
    """An input file or value (mesh, URDF, pickle, point cloud) is missing or malformed."""


class MissingDependency(QuadnavError, RuntimeError):
    """A package quadnav (or a library it uses) imports is not installed.

    Not bad input: the environment is incomplete. The command line says which package is
    missing and exits with its own code (3), so a sweep script can tell the two apart.
    """

    def __init__(self, package: str, context: str = "") -> None:
        self.package = package
        where = f" ({context})" if context else ""
        # import names whose distribution is called otherwise (pip install foxglove is a
        # different project altogether)
        dist = DISTRIBUTIONS.get(package.split(".")[0], package)
        super().__init__(
            f"the Python package {package!r} is not installed{where}; install it "
            f"(python -m pip install {dist}) - this is an incomplete environment, "
            "not a mistake in the config"
        )


DISTRIBUTIONS = {
    "foxglove": "foxglove-sdk",
    "fcl": "python-fcl",
    "hydra": "hydra-core",
    "yaml": "pyyaml",
    "sklearn": "scikit-learn",
}


def missing_dependency(exc: BaseException, context: str = "") -> MissingDependency | None:
    """A MissingDependency for an ImportError raised inside a third-party library, else None.

    ``exc`` or any exception in its cause chain counts. A module of quadnav itself, or one
    the user named (``own``), missing is not a dependency problem: the caller reports that.
    """
    seen: BaseException | None = exc
    while seen is not None:
        if isinstance(seen, MissingDependency):  # already says what and where (a data package)
            return seen
        if isinstance(seen, ModuleNotFoundError):
            # trimesh re-raises a deferred import error from its arguments only, so the
            # module's name may be in the message alone
            name = seen.name or _named_module(str(seen))
            top = name.split(".")[0] if name else None
            if top and top != "quadnav":
                return MissingDependency(top, context)
        seen = seen.__cause__ or seen.__context__
    return None


def _named_module(message: str) -> str | None:
    match = re.search(r"No module named '([^']+)'", message)
    return match.group(1) if match else None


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
