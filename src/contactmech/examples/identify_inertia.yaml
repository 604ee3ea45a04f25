# A two-link arm's inertial parameters from 4 s of sum-of-sines motion with 1 % torque noise
# (torques from the arm's own dynamics). The robot gives the kinematics and the nominal
# parameters that fix what the torques cannot see.
problem: inertia
data: identify_inertia.csv
robot:
  name: arm
  links:
    - {length: 0.5, mass: 2.0}
    - {length: 0.4, mass: 1.0}
gravity: [0.0, -9.81]
tolerance: 0.05
