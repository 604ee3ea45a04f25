# A ball launched sliding without spin on a table (3-D): friction slows it and spins it up
# until it rolls, at t* = 2 v0 / (7 mu g) with v = 5 v0 / 7 (here t* = 0.097 s, v = 0.714 m/s).
dimension: 3
timestep: 0.001
duration: 0.3
gravity: [0, 0, -9.81]
static:
  - {type: plane, point: [0, 0, 0], normal: [0, 0, 1], mu: 0.3}
bodies:
  - name: ball
    shape: {type: sphere, radius: 0.05}
    mass: 1.0
    mu: 0.3
    position: [0, 0, 0.05]
    velocity: [1.0, 0, 0]
