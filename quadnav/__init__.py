"""quadnav: config-driven experiments in quadruped navigation over obstacle-filled terrain.

The pipeline (see ``quadnav.pipeline``): world -> height map -> gradient map -> foothold
cost map -> scatter list -> body path -> footstep plan -> motion -> (physics replay) ->
run directory.
"""

__version__ = "0.1.0"


def __getattr__(name: str):
    # quadnav.run / quadnav.Result, imported on first use: `import quadnav` stays light and
    # loads no Hydra (only quadnav.app does, for the command line and compose)
    if name in ("run", "Result"):
        from quadnav import api

        return getattr(api, name)
    raise AttributeError(f"module 'quadnav' has no attribute {name!r}")
