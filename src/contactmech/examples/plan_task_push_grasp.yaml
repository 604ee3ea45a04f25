# A push-grasp under pose uncertainty (Dogar & Srinivasa 2010): a 5 x 3 cm box is somewhere
# within +-2 cm and +-15 degrees of its expected pose. A direct grasp with 3 cm fingers
# captures about two thirds of that region (closed form in
# contactmech.planning.push_grasp.gripper); the planner instead lowers the open hand behind
# the region and sweeps the box against its palm before closing, which captures it from
# every pose of the region in the quasi-static sweep.
problem: push_grasp
slider:
  shape: {type: box, size: [0.05, 0.03]}
  mass: 0.2
  mu_ground: 0.35
pose: [0.0, 0.0, 0.0]
uncertainty: [0.02, 0.02, 0.2618]
gripper:
  max_opening: 0.1
  finger: [0.01, 0.03]
  mu: 0.5
  yaw: [-0.35, 0.35]
obstacles:
  - {type: polygon, vertices: [[0.12, -0.2], [0.14, -0.2], [0.14, 0.2], [0.12, 0.2]]}
