# Imitate dmp_demonstration.csv (a 2 s reach from (0, 0) to (1, 0) with a wave in y) and
# roll it out to a new goal, 1.5 times slower. y starts and ends at 0: the DMP scales it by
# the demonstration's amplitude (the start = goal fallback), x by (g - y0).
demonstration: dmp_demonstration.csv
start: [0.2, 0.1]
goal: [1.5, 0.1]
tau: 3.0
dt: 0.001
n_basis: 30
