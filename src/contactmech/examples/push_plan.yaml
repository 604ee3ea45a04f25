# Push planning (Hogan and Rodriguez, WAFR 2016): plan sticking pushes that take Hogan & Rodriguez's 9 cm square (1.053 kg,
# mu_ground 0.35, mu_pusher 0.3) to a turned goal around a round obstacle.
# `contactmech plan-push` plans with the exact limit surface and replays the plan in the
# push simulator (exact surface): it must end within 5 mm and 3 degrees of the goal.
problem: push                 # optional here; lets `contactmech plan` read the file too
slider:
  shape: {type: box, size: [0.09, 0.09]}
  mass: 1.053
  mu_ground: 0.35
  pressure: uniform
limit_surface: exact
pusher:
  mu: 0.3
  faces: [left, right, top, bottom]
  speed: 0.05
start: [0.0, 0.0, 0.0]
goal: [0.4, 0.05, 0.8]
obstacles:
  - {type: circle, center: [0.2, 0.0], radius: 0.05}
timestep: 0.05
