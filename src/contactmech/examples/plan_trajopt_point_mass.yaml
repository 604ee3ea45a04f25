# Contact-implicit trajectory optimisation (docs/errata.md, planning: the point mass): the point mass of notes §2.4.1 on the ground, moved by a horizontal
# force u from rest at x = 0 to rest at x = 1 m in 2 s with least ∫ u² dt.
# Closed form (contactmech.planning.trajopt): with T = 2 s > tau* = sqrt(6 Δx / (mu g))
# = 1.428 s the optimum sticks, slides for tau* and sticks again: ∫ u² = 16.49 N² s.
problem: trajopt
model: point_mass
name: point mass, rest to rest through friction
mass: 1.0          # kg
mu: 0.3
start: 0.0         # m
goal: 1.0          # m
duration: 2.0      # s
knots: 40          # intervals of 0.05 s
force_limit: 10.0  # N: |u| <= 10 (the optimum needs at most 5.9 N)
