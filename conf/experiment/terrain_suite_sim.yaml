# @package _global_
# experiment=terrain_suite_sim: the terrain suite judged in physics. Every world of the suite,
# 2 seeds each, replayed in pybullet (sim=pybullet): a run succeeds only if the replay does not
# fall and its torso ends within goal_tolerance_m of the goal. A kinematic check can be fooled;
# the replay is the judge.
#   quadnav experiment=terrain_suite_sim                 (12 runs; 'seed=range(10)' for all)
defaults:
  - terrain_suite
  - override /sim: pybullet
  - _self_
hydra:
  sweeper:
    params:
      seed: range(2)
  sweep:
    dir: results/sweeps/terrain_suite_sim
