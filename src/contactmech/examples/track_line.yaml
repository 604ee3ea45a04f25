# Track the straight-line push of push_mpc_line.yaml (its first 4 s, starting 15 degrees off
# the line) from noisy vision at 11 Hz with a 1 s dropout and the pusher's force/torque sensor.
task: push_mpc_line.yaml
duration: 4.0
vision: {sigma: [0.002, 0.002, 0.035], rate: 11, dropout: [1.5, 2.5]}
force_torque: {noise: 0.05}
seed: 0
