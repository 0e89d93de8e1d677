# Terrain from any mesh file trimesh reads: OBJ, STL, PLY, OFF, GLB (quadnav.world.mesh_file.MeshFileWorld).
_target_: quadnav.world.mesh_file.MeshFileWorld
name: mesh               # world name in result rows
seed: ${seed}            # unused here
path: example_terrain.obj   # mesh file: relative to the current directory, else to worlds/
region: null             # [xmin, ymin, xmax, ymax]; null = the mesh's xy bounds (1 mm inside)
start: null              # torso start [x, y, yaw]; null = middle of the region's left edge, 15 % in
goal: null               # torso goal [x, y, yaw]; null = middle of the region's right edge, 15 % in
