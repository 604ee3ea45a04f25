timestep: 0.01
duration: 0.2
gravity: [0, -9.81]
static:
  - {type: halfplane, point: [0, 0], normal: [0, 1], mu: 0.5}
bodies:
  - name: box
    shape: {type: box, size: [0.2, 0.1]}
    mass: 1.0
    position: [0, 0.05]
    angle: 0.0
    velocity: [1.0, 0.0]
    angular_velocity: 0.0
    mu: 0.5
    restitution: 0.0
  - name: tri
    shape: {type: polygon, vertices: [[0, 0], [0.2, 0], [0, 0.2]]}
    mass: 0.5
    position: [1, 0.5]
