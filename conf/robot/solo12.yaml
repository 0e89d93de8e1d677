# The solo12 robot: spec in robots/solo12/robot.yaml; URDF and meshes from example-robot-data (pip install ".[robots]")
_target_: quadnav.robot.model.RobotModel
spec: solo12                # a name under robots/, a folder or a robot.yaml path
name: solo12                # the robot's name in result rows
ik_tolerance: 1.0e-4    # metres: a foot this close to its target counts as reached
ik_angle_tolerance: 1.0e-3  # radians: the same for commanded foot orientations
ik_max_iterations: 60   # damped-least-squares iterations before IK reports failure
ik_damping: 0.01        # DLS damping (metres): bounds the steps near singularities
reach_cache_dir: ~/.cache/quadnav/reach  # sampled reach cached here (null: memory only)
support_margin: null    # support-triangle safety margin (m) for the crawl and the step planner's torso-shift check alike; null = robots/<name>/robot.yaml's
