# Two flat fingers squeeze a 6 cm box (0.2 kg, mu = 0.5) and lift it (3-D). Each finger pushes
# inward with F and upward with (m_finger + m_box / 2)(g + a), a = 1 m/s^2: the box is held iff
# 2 mu F >= m (g + a) = 2.162 N, i.e. F >= 2.162 N; here F = 2.4 N holds it (set force x below
# 2.162 N and the box slides out, at g + a - 2 mu F / m relative to the fingers).
dimension: 3
timestep: 0.001
duration: 0.5
gravity: [0, 0, -9.81]
bodies:
  - {name: box, shape: {type: box, size: [0.06, 0.06, 0.06]}, mass: 0.2, mu: 0.5,
     position: [0, 0, 0]}
  - {name: left, shape: {type: box, size: [0.02, 0.06, 0.06]}, mass: 0.1, mu: 0.5,
     position: [-0.04, 0, 0], force: [2.4, 0, 2.162]}
  - {name: right, shape: {type: box, size: [0.02, 0.06, 0.06]}, mass: 0.1, mu: 0.5,
     position: [0.04, 0, 0], force: [-2.4, 0, 2.162]}
