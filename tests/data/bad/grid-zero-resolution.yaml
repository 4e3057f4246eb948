image: images/good.pgm
resolution: 0
origin: [0.0, 0.0, 0.0]
