"""quadnav: config-driven experiments in quadruped navigation over obstacle-filled terrain.

The pipeline (see ``quadnav.pipeline``): world -> height map -> gradient map -> foothold
cost map -> scatter list -> body path -> footstep plan -> motion -> (physics replay) ->
run directory.
"""

__version__ = "0.1.0"
