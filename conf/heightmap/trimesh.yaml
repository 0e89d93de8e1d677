# Height map by embree ray casting in trimesh (quadnav.maps.trimesh_heightmap.TrimeshHeightMapper).
_target_: quadnav.maps.trimesh_heightmap.TrimeshHeightMapper
resolution: 0.02         # metres per cell (> 0)
