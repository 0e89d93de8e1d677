# Height map by pybullet rayTestBatch in a DIRECT client (quadnav.maps.pybullet_heightmap.PybulletHeightMapper).
_target_: quadnav.maps.pybullet_heightmap.PybulletHeightMapper
resolution: 0.02         # metres per cell (> 0)
num_threads: 0           # rayTestBatch worker threads; 0 = all cores
