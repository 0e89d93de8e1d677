# Height map from a point cloud (quadnav.maps.pointcloud.PointCloudHeightMapper): a file, or a
# simulated pybullet depth camera looking at the world. Writes map_rmse_m (against the ray-cast
# map, over the observed cells) and observed_fraction into result.json.
_target_: quadnav.maps.pointcloud.PointCloudHeightMapper
resolution: 0.02           # metres per cell (> 0)
source: camera             # camera: simulated depth camera; file: read heightmap.path
path: null                 # source=file: .ply (trimesh), .xyz/.txt/.csv/.pcd (ASCII x y z), .npy ((n, >=3) array), world frame
nan_policy: raise          # a file with NaN/inf points: raise (error naming the file) or drop those points
reduce: max                # per-cell height: max, percentile (robust max), nearest (point nearest the cell centre)
percentile: 95.0           # reduce=percentile: which percentile of the cell's z values
min_points: 1              # cells with fewer points are unobserved (NaN)
max_hole_cells: 16         # unseen islands up to this many cells are filled from the nearest observed cell; larger stay NaN
max_gap_cells: 4           # unseen strips up to this many cells wide between observed cells are filled the same way: the
                           # dropped pixels along a depth edge (a riser) leave such a strip across the whole map
noise_sigma: 0.0           # camera: Gaussian range noise (metres)
dropout: 0.0               # camera: fraction of depth pixels lost at random, in [0, 1)
max_surface_slope_deg: 80.0  # camera: points on surfaces steeper than this (walls, depth edges) are dropped; 90 keeps all
normal_baseline_px: 2      # camera: surface normals from the pixels this far to each side (larger = less noise-sensitive)
camera:                    # camera intrinsics (pinhole)
  width: 320               # pixels
  height: 240              # pixels
  fov_deg: 60.0            # vertical field of view (degrees)
  near: 0.05               # near clip plane (metres)
  far: 12.0                # far clip plane (metres); depth 1.0 = nothing seen
layout: overhead           # overhead: a grid of downward cameras covering the region; path: a mast camera along start -> goal
view_height_m: 3.0         # camera height above the top of the terrain (metres)
overlap: 0.2               # overhead: fraction by which neighbouring footprints overlap
pitch_deg: 45.0            # path: camera pitch below the horizon (degrees)
spacing_m: 1.0             # path: distance between views along the line (metres)
views: null                # explicit views [[eye_x, eye_y, eye_z, target_x, target_y, target_z], ...]; overrides layout
compare: true              # also ray cast the world (heightmap=trimesh) for map_rmse_m / map_max_err_m
seed: 0                    # noise seed when no generator is passed (the runner passes one seeded by `seed`)
