# The shipped mug (a cup made in code: 4 cm radius, 10 cm tall, 5 mm walls; see
# examples/object_mug.yaml) dropped tilted on a table. It is not convex: the 3-D step
# simulates it as the compound of its floor prism and 48 convex wall sectors
# (contactmech.dynamics.spatial_mug), whose union is the mug and whose mass properties are
# its own. It lands on its rim and comes to rest upright on its floor.
dimension: 3
timestep: 0.002
duration: 0.2
gravity: [0, 0, -9.81]
friction: {model: pyramid, edges: 8}
static:
  - {type: box, size: [0.5, 0.5, 0.04], position: [0, 0, -0.02], mu: 0.6}
bodies:
  - name: mug
    shape: {type: mug, radius: 0.04, height: 0.1, wall: 0.005, segments: 48}
    mass: 0.3
    position: [0, 0, 0.06]             # the centre of mass (4.3 cm above the floor)
    orientation: [0.9962, 0.0872, 0, 0]  # tilted 10 degrees about x
    mu: 0.6
