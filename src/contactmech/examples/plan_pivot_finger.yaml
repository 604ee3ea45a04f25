# Quasi-dynamic pivoting with a finger (contactmech.planning.pivot): the cube of plan_pivot.yaml, driven by
# one finger contact at a fixed point of its right face, 3 cm above the centre, with its own
# friction (mu = 0.6); the corner must stick on the table (mu = 0.5). The finger pushes into
# the face and, with friction, lifts: the least ½|f|² over the table and finger forces.
# Solve with: contactmech plan FILE [--json] [--plot FILE.png] [--animate FILE.gif]
problem: pivot
name: pivot a cube with a finger
variant: finger
size: [0.1, 0.1]
mass: 0.5
corner: [0, 0]
start_angle: 0
goal_angle: 0.7853981633974483   # 45 degrees, in radians
steps: 20
time_step: 0.05
mu: 0.5
Q_f: 1
finger:
  point: [0.05, 0.03]   # body frame: on the right face (x = a/2)
  mu: 0.6
