# Push MPC (Hogan and Rodriguez, WAFR 2016): track a figure-eight (two circles of radius 0.15 m, 0.05 m/s: one loop is
# 37.7 s) with the family-of-modes MPC; the plant is the push simulator with the exact
# limit surface. The RMS position error over the loop should stay under 5 mm.
slider:
  shape: {type: box, size: [0.09, 0.09]}
  mass: 1.053
  mu_ground: 0.35
  pressure: uniform
pusher:
  mu: 0.3
  face: left
reference: {type: figure8, radius: 0.15, speed: 0.05}
initial_offset: [0.0, 0.0, 0.0, 0.0]
plant: exact
mpc: {method: fom, horizon: 35, dt: 0.03, Q: [30, 30, 1, 0], Q_N: [6000, 6000, 200, 0], R: [0.5, 0.5, 0.005]}
duration: 37.7
