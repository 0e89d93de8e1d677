# Collision checking with pybullet DIRECT client, one body per primitive, getClosestPoints
_target_: quadnav.collision.pybullet_backend.PybulletChecker
stance_tolerance: 0.02   # metres a stance foot may sink into the ground without a collision
contact_margin: 0.001    # metres: a link nearer the world than this touches it (a swing foot must clear)
distance_horizon: 0.1    # metres: signed distances farther than this are reported as +inf
height_cell: 0.25        # metres: cell of the broad phase's world height bound
