# A cup without a handle: a thin-walled plastic cup, tapered.
name: cup
description: Plastic cup without a handle, 6 cm base to 8 cm rim, 2 mm wall.
shape:
  type: cup
  bottom_radius: 0.03
  top_radius: 0.04
  height: 0.09
  wall: 0.002
  base: 0.003
density: 1000
friction: 0.6
color: [0.9, 0.3, 0.2]
