grasps:
  - name: g-torsion
    contacts:
      - {point: [-1, 0, 0], normal: [1, 0, 0], mu: 0.5, model: soft, torsion: 0.1}
      - {point: [1, 0, 0], normal: [-1, 0, 0], mu: 0.5, torsion: 0.1}
