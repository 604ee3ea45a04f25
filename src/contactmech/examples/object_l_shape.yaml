# An L-shaped prism's outline with 1 cm thin walls (notes §2.2.4): a parallel jaw must close
# on the near wall, not span the whole L.
name: l_shape
shape: polygon
vertices: [[0, 0], [0.1, 0], [0.1, 0.01], [0.01, 0.01], [0.01, 0.08], [0, 0.08]]
