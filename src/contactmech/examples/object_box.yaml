# A 10 cm x 6 cm box, for `contactmech plan-grasp`.
name: box
shape: box
size: [0.1, 0.06]
