"""``experiment=tune_steps``: Hydra's Optuna sweeper over the step planner's weights.

The sweeper asks Optuna for a weight setting, launches one Hydra job with it as overrides and
reads back the float the job returns. A single run says little about a weight setting, so one
job is one *trial*: :func:`trial` (which ``quadnav``'s app calls for a config with a ``tune``
node) runs the training set, ``tune.worlds`` x ``tune.seeds``, each a terrain-suite run in its
own directory below the job's, and returns the objective of ``quadnav.io.tuning.score``. After
the first trial the maps and body paths come from the stage cache (the weights are not in their
keys), so a trial costs the step search and the walk.

When the sweep ends, :class:`TuneReport` runs the best weights and the defaults on the
held-out seeds and writes ``tune_steps.md``; ``python -m quadnav.app.tuning SWEEP_DIR`` does
it again (finished runs skip themselves).
"""

from __future__ import annotations

import json
import logging
import multiprocessing
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from hydra.core.global_hydra import GlobalHydra
from hydra.core.hydra_config import HydraConfig
from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from quadnav.io import tuning

log = logging.getLogger("quadnav.app.tuning")

STATE_FILE = ".tune.json"
# keys a trial's runs set themselves, never passed on to them (world.goal=... is passed on)
_OWN_KEYS = ("experiment", "world", "seed")


def _own(override: str) -> bool:
    key = override.lstrip("+~").split("=", 1)[0]
    return key in _OWN_KEYS or key.split(".")[0] == "tune"  # tune.* is the tuning's, not a run's


def run_overrides(tune: DictConfig, task_overrides: list[str]) -> list[str]:
    """The overrides every run of a trial starts from: ``tune.run_overrides`` (the terrain
    suite's settings), then the job's own (its weights, ``cache=...``), less ``_OWN_KEYS``."""
    passed = [o for o in task_overrides if not _own(o)]
    return [*tune.run_overrides, *passed]


def run_set(
    base: list[str], worlds: list[str], seeds: list[int], out_root: Path, n_jobs: int = 1
) -> list[dict[str, Any]]:
    """One run per world x seed into ``out_root/<world>,seed=<seed>``; their result rows."""
    pairs = [(w, s) for w in worlds for s in seeds]
    jobs = [([*base, f"world={w}", f"seed={s}"], out_root / f"{w},seed={s}") for w, s in pairs]
    if n_jobs <= 1:
        return [_run_one(*job) for job in jobs]
    # fresh processes: pybullet and Hydra's global state are not fork-safe
    with ProcessPoolExecutor(n_jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        return list(pool.map(_run_one, *zip(*jobs, strict=True)))


def _run_one(overrides: list[str], out_dir: Path) -> dict[str, Any]:
    from quadnav.app.config import compose
    from quadnav.app.runner import run

    # compose() clears Hydra's global state, which the sweeper around this job still uses
    kept = GlobalHydra.instance().hydra
    try:
        cfg = compose(overrides)
    finally:
        GlobalHydra.instance().hydra = kept
    return run(cfg, out_dir)


def trial(cfg: DictConfig, out_dir: Path) -> float:
    """One Optuna trial: the training runs with this job's weights; returns the objective."""
    hc = HydraConfig.get()
    tune = cfg.tune
    base = run_overrides(tune, list(hc.overrides.task))
    rows = run_set(base, list(tune.worlds), list(tune.seeds), out_dir, int(tune.n_jobs))
    result = tuning.score(rows, float(tune.expansion_weight))
    params = {str(k): OmegaConf.select(cfg, str(k)) for k in hc.sweeper.get("params") or {}}
    record = {"number": int(hc.job.num), "params": params, **result}
    record["run_rows"] = [tuning.run_summary(r) for r in rows]
    (out_dir / tuning.TRIAL_FILE).write_text(json.dumps(record, indent=1))
    return float(result["objective"])


def sweep_facts(config: DictConfig) -> dict[str, Any]:
    """What the held-out check needs of the sweep's config, as plain values (kept in
    ``.tune.json``: Hydra's Optuna sweeper saves no ``multirun.yaml``)."""
    keys = [str(k) for k in config.hydra.sweeper.params]
    return {
        "tune": OmegaConf.to_container(config.tune, resolve=True),
        "defaults": {k: OmegaConf.select(config, k) for k in keys},  # the sweep's base values
        "task": list(config.hydra.overrides.task),
    }


def held_out_report(sweep_dir: Path) -> Path:
    """Run the defaults and the best weights on the held-out seeds; write ``tune_steps.md``."""
    state = _read_state(sweep_dir)
    tune = OmegaConf.create(state["facts"]["tune"])
    best = tuning.read_best(sweep_dir)["best_params"]
    base = run_overrides(tune, state["facts"]["task"])
    worlds, seeds = list(tune.held_out.worlds), list(tune.held_out.seeds)
    n = int(tune.n_jobs)
    t0 = time.time()
    tuned_overrides = [f"{k}={v}" for k, v in best.items()]
    out = sweep_dir / "held_out"
    held = {
        "default": run_set(base, worlds, seeds, out / "default", n),
        "tuned": run_set(base + tuned_overrides, worlds, seeds, out / "tuned", n),
    }
    training = None
    if tune.defaults_on_training:  # the defaults' own score on the training runs, for scale
        out = sweep_dir / "defaults_on_training"
        training = run_set(base, list(tune.worlds), list(tune.seeds), out, n)
    report = {
        "defaults": state["facts"]["defaults"],
        "best_params": best,
        "held_out": held,
        "defaults_on_training": training,
        "expansion_weight": float(tune.expansion_weight),
        "worlds": list(tune.worlds),
        "seeds": list(tune.seeds),
        "held_out_worlds": worlds,
        "held_out_seeds": seeds,
        "command": [
            "quadnav " + " ".join(state.get("argv") or []),
            f"python -m quadnav.app.tuning {sweep_dir}   # the held-out check and this table again",
        ],
        "commit": held["default"][0].get("git_commit") if held["default"] else None,
        "wall_s": state.get("trials_wall_s") or 0.0,
        "held_out_wall_s": time.time() - t0,
    }
    path = tuning.write_table(sweep_dir, report)
    print(path.read_text(), flush=True)
    return path


def _read_state(sweep_dir: Path) -> dict[str, Any]:
    try:
        return json.loads((sweep_dir / STATE_FILE).read_text())
    except (OSError, ValueError):
        return {}


class TuneReport(Callback):
    """Times the trials, then (when the sweep ends) the held-out check and the table."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        state = {"started": time.time(), "argv": sys.argv[1:], "facts": sweep_facts(config)}
        (sweep_dir / STATE_FILE).write_text(json.dumps(state))

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        state = _read_state(sweep_dir)
        state["trials_wall_s"] = time.time() - state.get("started", time.time())
        (sweep_dir / STATE_FILE).write_text(json.dumps(state))
        held_out_report(sweep_dir)


class TrialProgress(Callback):
    """``[tune] trial 3: objective 0.6656 (4/6 walks, ...); best 0.8331 (trial 1)`` per trial.

    Stands in for ``SweepProgress``, which ends a sweep with exit 1 when any run failed: in a
    tuning sweep a failed run is data (a low objective), not a failed sweep.
    """

    def __init__(self, stream: str = "stderr") -> None:
        self.stream = sys.stderr if stream == "stderr" else sys.stdout

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        out_dir = Path(config.hydra.runtime.output_dir)
        path = out_dir / tuning.TRIAL_FILE
        if not path.exists():
            return  # the trial raised; Hydra's log has why
        t = json.loads(path.read_text())
        trials = tuning.read_trials(out_dir.parent)
        best = max(trials, key=lambda x: x["objective"])
        print(
            f"[tune] trial {t['number']}: objective {t['objective']:.4f} ({t['successes']}/"
            f"{t['runs']} walks, median {t['median_step_expansions']:.0f} step expansions); "
            f"best so far {best['objective']:.4f} (trial {best['number']})",
            file=self.stream,
            flush=True,
        )


def main(argv: list[str] | None = None) -> int:
    """``python -m quadnav.app.tuning SWEEP_DIR``: the held-out check and the table again."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m quadnav.app.tuning SWEEP_DIR", file=sys.stderr)
        return 2
    held_out_report(Path(args[0]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
