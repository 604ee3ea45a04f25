# A table-top scene for `contactmech perceive`: the shipped L-shape, can (cylinder) and box on a table,
# seen by a Kinect-like depth camera from above and in front.
camera:
  fx: 525
  width: 640
  height: 480
  position: [0.55, 0.05, 0.5]
  look_at: [0.0, 0.0, 0.0]
  up: [0, 0, 1]
table:
  size: [0.8, 0.8]
  height: 0.0
objects:
  - file: object_l_shape.yaml
    thickness: 0.03
    position: [-0.02, -0.2, 0.015]
    orientation: [0.9659258, 0, 0, 0.2588190]   # 30 deg about z
  - file: object_cylinder.yaml
    position: [0.0, 0.05, 0.06]
  - file: object_box.yaml
    thickness: 0.04
    position: [-0.12, 0.17, 0.02]
    orientation: [0.8660254, 0, 0, -0.5]         # -60 deg about z
noise:
  gaussian: 0.0015      # 1.5 mm at 1 m (Khoshelham & Elberink 2012)
  quantum: 0.0005
seed: 0
