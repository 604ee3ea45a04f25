# A push-grasp task (contactmech plan-task): a 14 x 6 cm box lies along x; the parallel-jaw
# gripper opens 8 cm and can only close along x (hand angles within +-20 degrees of the world
# x axis), so the box is too wide for it as it lies. The planner pushes it (sticking pushes
# inside their motion cones) until its 6 cm side faces the jaws, then grasps; the pushes are
# replayed with the exact limit surface and the closing of the jaws in the Stewart-Trinkle
# simulator, which must end in a force-closure grasp.
problem: push_grasp
slider:
  shape: {type: box, size: [0.14, 0.06]}
  mass: 0.5
  mu_ground: 0.35
  pressure: uniform
pose: [0.0, 0.0, 0.0]
gripper:
  max_opening: 0.08
  finger: [0.01, 0.04]
  mu: 0.5
  yaw: [-0.35, 0.35]
  speed: 0.05
