# The pusher's friction coefficient from 80 pushes on the face of a 9 cm square (our
# quasi-static pusher-slider model, pusher mu = 0.3, 1 % force noise). Pushes that slide
# along the face put the force on the edge of the friction cone; slip_speed tells them apart.
problem: friction
data: identify_friction.csv
slip_threshold: 1.0e-6
tolerance: 0.1
