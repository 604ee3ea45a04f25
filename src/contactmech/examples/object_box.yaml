# A 10 cm x 6 cm box, for `contactmech plan-grasp`.
problem: grasp   # optional here; lets `contactmech plan` read the file too
name: box
shape: box
size: [0.1, 0.06]
