description: >
  A box slides to rest on an instrumented floor contact: a force/torque sensor on the box (world
  frame, 1 % noise) and a tactile row of 8 cells along its bottom face.
timestep: 0.001
duration: 0.5
static:
  - {type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.4}
bodies:
  - name: box
    shape: {type: box, size: [0.2, 0.1]}
    mass: 1.0
    position: [0, 0.05]
    velocity: [1.0, 0.0]
    mu: 0.4
sensors:
  - {type: force_torque, body: box, name: box_ft, frame: world, noise: [0.1, 0.002]}
  - {type: tactile, body: box, name: sole, taxels: 8, spacing: 0.025, origin: [0, -0.05], noise: 0.02}
