# The grasp-file example of docs/file-formats.md (a two-finger pinch of a bar, notes Fig. 2.12).
grasps:
  - name: pinch
    center: [0, 0]
    friction_edges: 8
    contacts:
      - {point: [-1, 0], normal: [1, 0], mu: 0.5, model: hard}
      - {point: [1, 0], normal: [-1, 0], mu: 0.5, model: hard}
