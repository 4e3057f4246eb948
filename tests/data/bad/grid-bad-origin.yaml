image: images/good.pgm
resolution: 0.05
origin: [1.0, 2.0]
