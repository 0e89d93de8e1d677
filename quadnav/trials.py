"""Random trials (the report's "future testing"): seeded random start and goal poses.

``experiment=random_trials`` sets ``world.start`` and ``world.goal`` to
``${trial_pose:start,${seed},${world.region},${trial.margin},${trial.min_distance}}`` (and
``goal``). ``register_resolvers()`` must run before a config is resolved (``quadnav.cli``
and ``quadnav.config.compose`` call it). The same seed always gives the same poses, and
the start and goal of one trial come from one stream, so they are at least
``min_distance`` apart.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from omegaconf import OmegaConf

from quadnav.errors import ConfigError

RESOLVER = "trial_pose"


def trial_poses(
    seed: int,
    region: Sequence[float],
    margin: float = 1.0,
    min_distance: float = 3.0,
    tries: int = 1000,
) -> tuple[list[float], list[float]]:
    """Start and goal ``[x, y, yaw]``: ``margin`` inside ``region``, ``min_distance`` apart."""
    xmin, ymin, xmax, ymax = (float(v) for v in region)
    lo, hi = np.array([xmin + margin, ymin + margin]), np.array([xmax - margin, ymax - margin])
    if np.any(hi <= lo):
        raise ConfigError(
            f"trial.margin={margin}: leaves no room inside world.region={list(region)}"
        )
    if min_distance > float(np.linalg.norm(hi - lo)):
        raise ConfigError(
            f"trial.min_distance={min_distance}: longer than the diagonal inside trial.margin"
        )
    rng = np.random.default_rng(int(seed))
    for _ in range(tries):
        start, goal = rng.uniform(lo, hi), rng.uniform(lo, hi)
        if np.linalg.norm(goal - start) >= min_distance:
            break
    yaw = rng.uniform(-np.pi, np.pi, size=2)
    return [float(start[0]), float(start[1]), float(yaw[0])], [
        float(goal[0]),
        float(goal[1]),
        float(yaw[1]),
    ]


def _resolve(which: str, seed, region, margin=1.0, min_distance=3.0) -> list[float]:
    if which not in ("start", "goal"):
        raise ConfigError(f"${{{RESOLVER}:{which},...}}: the first argument must be start or goal")
    start, goal = trial_poses(int(seed), list(region), float(margin), float(min_distance))
    return start if which == "start" else goal


def register_resolvers() -> None:
    """Register ``${trial_pose:...}`` with OmegaConf (idempotent)."""
    if not OmegaConf.has_resolver(RESOLVER):
        OmegaConf.register_new_resolver(RESOLVER, _resolve)


try:  # the callback is only needed under Hydra; the pose maths above works without it
    from hydra.experimental.callback import Callback
except ImportError:  # pragma: no cover
    Callback = object  # type: ignore[assignment,misc]


class TrialResolvers(Callback):  # type: ignore[misc,valid-type]
    """Registers ``${trial_pose:...}`` in every process that runs a job of the sweep.

    ``on_job_start`` runs inside Hydra's ``run_job`` before the task function, in the
    launching process (basic launcher) or in the worker (joblib, submitit), so the resolver
    exists wherever the job's config is resolved.
    """

    def on_multirun_start(self, config, **kwargs) -> None:
        register_resolvers()

    def on_run_start(self, config, **kwargs) -> None:
        register_resolvers()

    def on_job_start(self, config, **kwargs) -> None:
        register_resolvers()
