# No physics replay (quadnav.sim.base.NoSimulator): the sim_* result columns stay absent.
_target_: quadnav.sim.base.NoSimulator
