# Quasi-dynamic pivoting (contactmech.planning.pivot, after the notes' Planning Through Contact: Balancing and
# Pivoting): a 10 cm cube of 0.5 kg turns about its lower-left corner, which must stick on the
# table (mu = 0.5), from flat (0) to its balance angle (45 degrees: the centre over the corner)
# in 20 steps of 50 ms, driven by the least robot wrench at its centre (Q_w = Q_f = I).
# Solve with: contactmech plan FILE [--json] [--plot FILE.png] [--animate FILE.gif]
problem: pivot
name: pivot a cube with a wrench
variant: wrench
size: [0.1, 0.1]
mass: 0.5
corner: [0, 0]
start_angle: 0
goal_angle: 0.7853981633974483   # 45 degrees, in radians
steps: 20
time_step: 0.05
mu: 0.5
Q_w: 1
Q_f: 1
