description: >
  Impedance control against a rigid wall (tests/control/test_control_scenes.py): a two-link arm (l1 = l2 = 1 m, 1 kg
  each) starts at q = (0, pi/2) with its end effector at (1, 1) and is commanded 5 cm past the
  wall at x = 1.1 with K = 100 N/m, D = 20 N s/m and gravity compensation. Its capsule tip
  (radius 2.5 cm) stops the end-effector point at x_w = 1.075; at rest it presses with
  K (x_d - x_w) = 5 N.
timestep: 0.01
duration: 1.5
gravity: [0, -9.81]
static:
  - {type: halfplane, point: [1.1, 0], normal: [-1, 0], mu: 0.3}
robots:
  - name: arm
    base: [0, 0]
    links:
      - {length: 1.0, mass: 1.0, shape: capsule, width: 0.05, mu: 0.3}
      - {length: 1.0, mass: 1.0, shape: capsule, width: 0.05, mu: 0.3}
    joint_angles: [0, 1.5707963267948966]
    controller: {type: impedance, stiffness: 100, damping: 20, target: [1.125, 1.0]}
