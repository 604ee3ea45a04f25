# A mug-like cup generated in code (contactmech.grasp.mesh): 4 cm radius, 10 cm tall, 5 mm walls.
name: mug
shape: mug
radius: 0.04
height: 0.1
wall: 0.005
