# Push MPC: Hogan & Rodriguez's (WAFR 2016) straight-line test. The 9 cm square (1.053 kg,
# mu_ground 0.35, pusher mu 0.3) starts 15 degrees off the line's heading; the family-of-modes
# MPC (on the ellipsoidal limit surface) steers the push simulator (exact surface) back
# onto the line: `contactmech push-mpc` should end within 3 mm and 2 degrees after 10 s.
slider:
  shape: {type: box, size: [0.09, 0.09]}
  mass: 1.053
  mu_ground: 0.35
  pressure: uniform
pusher:
  mu: 0.3
  face: left
reference: {type: line, speed: 0.05, heading: 0.0}
initial_offset: [0.0, 0.0, 0.2618, 0.0]
plant: exact
mpc: {method: fom, horizon: 35, dt: 0.03, Q: [30, 30, 1, 0], Q_N: [6000, 6000, 200, 0], R: [0.5, 0.5, 0.005]}
duration: 10.0
