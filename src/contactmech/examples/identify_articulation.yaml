# A door handle tracked while the door opens by 80 degrees about a vertical hinge at
# (1, 2): 60 poses with 2 mm position and 0.3 degree orientation noise.
problem: articulation
data: identify_articulation.csv
position_noise: 0.002
angle_noise: 0.01
