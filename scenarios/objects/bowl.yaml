# The paper's bowl (a novel object): a wide flaring bowl, pinched at its rim.
name: bowl
description: Ceramic bowl, 8 cm base flaring to 14 cm at the rim.
shape:
  type: cup
  bottom_radius: 0.04
  top_radius: 0.07
  height: 0.06
  wall: 0.004
  base: 0.006
density: 2200
friction: 0.8
color: [0.9, 0.85, 0.7]
