# A can-sized cylinder: 3 cm radius, 12 cm tall, axis z, centred.
name: can
shape: cylinder
radius: 0.03
height: 0.12
