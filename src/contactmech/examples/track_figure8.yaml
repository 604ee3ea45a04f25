# Track the figure-eight push (push_mpc_figure8.yaml, its first 12 s) from noisy vision at
# 11 Hz (2 mm, 2 degrees) with a 1 s dropout and the pusher's force/torque sensor (0.05 N):
# the pushing tracker's estimate should beat raw vision and stay within a few millimetres
# while vision is away (`contactmech track track_figure8.yaml`).
task: push_mpc_figure8.yaml
duration: 12.0
vision: {sigma: [0.002, 0.002, 0.035], rate: 11, dropout: [5.0, 6.0]}
force_torque: {noise: 0.05}
seed: 0
