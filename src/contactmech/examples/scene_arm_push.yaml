description: >
  A two-link arm on a pedestal, its capsule tip behind a box on the floor, holding its start
  under task-space control (the scene of contactmech/ArmPush-v0, where the action drives the
  arm instead of this controller).
timestep: 0.002
duration: 0.5
gravity: [0, -9.81]
static:
  - {type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.5}
bodies:
  - name: box
    shape: {type: box, size: [0.08, 0.08]}
    mass: 0.3
    position: [0.5, 0.04]
    mu: 0.4
robots:
  - name: arm
    base: [0, 0.3]
    links:
      - {length: 0.4, mass: 1.0, shape: capsule, width: 0.05}
      - {length: 0.4, mass: 0.5, shape: capsule, width: 0.04}
    joint_angles: [0.35548, -1.86372]
    joint_limits: [[-1.5, 1.5], [-2.8, -0.05]]
    torque_limits: [30, 15]
    controller: {type: task_space, kp: 100, kd: 20}
