# The limit surface of a 10 cm square under uniform pressure (mu 0.4, f_n 5 N) from 120
# pushes of our exact surface with 0.5 % wrench noise: the convex quartic of Zhou et al.
# (tau_max / (mu f_n a) should come out near 0.3826). Try model: ellipsoid to compare.
problem: limit_surface
data: identify_limit_surface.csv
model: poly4
tolerance: 0.05
