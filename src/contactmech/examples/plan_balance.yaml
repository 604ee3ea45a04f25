# The notes' static-balance example (Planning Through Contact: Balancing and Pivoting):
# a unit square (a = 1, m = 1) balanced on its corner r = -(a/2)(1, 1), tilted by 30 degrees,
# mu = 0.3, g = 10, Q_w = Q_f = I. The contact frame is rotated into the object frame by
# R(30 deg) = [[cos, sin], [-sin, cos]]: its normal is R's second column (sin 30, cos 30).
# Gravity in the object frame is -m g (cos 30, sin 30, 0). Solve with: contactmech plan FILE
problem: balance
name: square on its corner
center: [0, 0]
contacts:
  - {point: [-0.5, -0.5], normal: [0.5, 0.8660254037844386], mu: 0.3}
mass: 1
gravity: 10
angle: 0.5235987755982988   # 30 degrees, in radians
Q_w: 1
Q_f: 1
