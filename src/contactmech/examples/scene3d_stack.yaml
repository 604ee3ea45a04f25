# Three 10 cm cubes stacked on a table in 3-D (dimension: 3): they rest without drift or sink,
# with a face manifold of four contacts per face pair.
dimension: 3
timestep: 0.001
duration: 0.5
gravity: [0, 0, -9.81]
friction: {model: pyramid, edges: 8}
static:
  - {type: plane, point: [0, 0, 0], normal: [0, 0, 1], mu: 0.5}
bodies:
  - {name: bottom, shape: {type: box, size: [0.1, 0.1, 0.1]}, mass: 1.0, position: [0, 0, 0.05]}
  - {name: middle, shape: {type: box, size: [0.1, 0.1, 0.1]}, mass: 1.0, position: [0, 0, 0.15]}
  - {name: top, shape: {type: box, size: [0.1, 0.1, 0.1]}, mass: 1.0, position: [0, 0, 0.25]}
