# The PushToPose environment's default scene (contactmech.envs, id contactmech/PushToPose-v0):
# Hogan & Rodriguez's 9 cm square (1.053 kg, mu_ground 0.35, pusher mu 0.3) pushed on its left
# face from the origin pose to a goal pose. A push-mpc file: the plan reference's goal is the
# episode's goal (the environment samples goals instead when made with random_goals=True, its
# registered default), duration the episode's time limit, mpc the expert's settings and its dt
# the environment's step, plant the environment's limit surface (ellipsoid: the compiled step),
# noise the observation noise.
slider:
  shape: {type: box, size: [0.09, 0.09]}
  mass: 1.053
  mu_ground: 0.35
  pressure: uniform
pusher:
  mu: 0.3
  face: left
reference: {type: plan, goal: [0.25, 0.05, 0.4]}
plant: ellipsoid
mpc: {method: fom, horizon: 35, dt: 0.03, v_max: 0.1}
duration: 9.0
