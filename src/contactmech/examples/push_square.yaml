# The push example of docs/file-formats.md: a 9 cm square block pushed off-centre by a point finger.
slider:
  shape: {type: box, size: [0.09, 0.09]}
  mass: 1.053
  mu_ground: 0.35
  pressure: uniform
limit_surface: ellipsoid
pusher:
  mu: 0.3
  contacts: [[-0.045, 0.02]]
  velocity: [0.05, 0.0]
duration: 2.0
timestep: 0.01
