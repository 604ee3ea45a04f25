description: >
  A DMP-driven hybrid position-force wipe (tests/control/test_dmp_wipe.py): a two-dimensional DMP imitates a
  demonstrated wiping pass (forward 0.4 m in 1 s, its speed scrubbing in two waves) and is
  rolled out from (0.3, 0) to (0.8, 0) over tau = 2 s, starting at t = 0.5 s. Hybrid control
  (Raibert & Craig 1981) in the world frame: task x, along the floor, follows the DMP's
  rollout (position, K = 400 N/m, D = 30 N s/m); task y, the floor's normal, is force
  controlled to push with f_d = 5 N (PI on the measured force). Before the stroke the force
  servo makes the approach from 1 cm above the floor. With decoupling on, the force axis
  cancels the arm's inertial coupling to the tangential force (and the free axis feeds the
  DMP's acceleration forward and cancels the measured friction while sliding), so the normal
  force stays within 3 % of 5 N over the stroke against Coulomb friction mu = 0.3.
timestep: 0.01
duration: 3.0
gravity: [0, -9.81]
static:
  - {type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.3}
robots:
  - name: arm
    base: [0, 0.5]
    links:
      - {length: 0.5, mass: 1.0, shape: capsule, width: 0.04, mu: 0.3}
      - {length: 0.5, mass: 0.5, shape: capsule, width: 0.04, mu: 0.3}
    joint_angles: [-0.0234, -1.9586]  # elbow up, end effector at (0.3, 0.03): 1 cm above contact
    controller:
      type: dmp_hybrid
      frame_angle: 0.0
      selection: [1, 0]          # task x (along the floor): position from the DMP; task y: force
      force: [0.0, -5.0]         # N, pushed on the floor (downwards)
      demonstration:                  # rows [t, x, y] (s, m): 0.4 s(t) + 0.025 sin(4 pi s(t)), s min-jerk
        - [0.00, 0.0000, 0.0]
        - [0.04, 0.0004, 0.0]
        - [0.08, 0.0032, 0.0]
        - [0.12, 0.0102, 0.0]
        - [0.16, 0.0224, 0.0]
        - [0.20, 0.0398, 0.0]
        - [0.24, 0.0603, 0.0]
        - [0.28, 0.0797, 0.0]
        - [0.32, 0.0932, 0.0]
        - [0.36, 0.1001, 0.0]
        - [0.40, 0.1082, 0.0]
        - [0.44, 0.1308, 0.0]
        - [0.48, 0.1737, 0.0]
        - [0.52, 0.2263, 0.0]
        - [0.56, 0.2692, 0.0]
        - [0.60, 0.2918, 0.0]
        - [0.64, 0.2999, 0.0]
        - [0.68, 0.3068, 0.0]
        - [0.72, 0.3203, 0.0]
        - [0.76, 0.3397, 0.0]
        - [0.80, 0.3602, 0.0]
        - [0.84, 0.3776, 0.0]
        - [0.88, 0.3898, 0.0]
        - [0.92, 0.3968, 0.0]
        - [0.96, 0.3996, 0.0]
        - [1.00, 0.4000, 0.0]
      start: [0.3, 0.0]
      goal: [0.8, 0.0]
      tau: 2.0
      start_time: 0.5
      n_basis: 30
      stiffness: 400
      damping: 30
      kp: 0.0                    # no proportional force feedback: the measured force is a step old
      ki: 20
      decoupling: true
