# Contact-implicit trajectory optimisation (Posa, Cantu and Tedrake 2014): a point finger (a 1 cm circle whose horizontal velocity is the input)
# starts 0.1 m from a 0.2 m, 1 kg box (mu = 0.4 on the table), pushes it from x = 0 to
# x = 0.3 m and lets go: the box ends at rest, the finger at least 2 cm away. The optimiser
# chooses when the finger touches and leaves (least ∫ u² dt).
problem: trajopt
model: push_box
name: finger pushes a box and lets go
box_size: 0.2      # m (square)
box_mass: 1.0      # kg
mu: 0.4            # box-table
finger_radius: 0.01
start_gap: 0.1     # m, finger surface to box face at t = 0
goal: 0.3          # m, box centre (starts at 0)
release_gap: 0.02  # m, least finger-box gap at t = T
duration: 2.0      # s
knots: 50          # intervals of 0.04 s
speed_limit: 1.0   # m/s
