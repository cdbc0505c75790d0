# The paper's ashtray (a novel object): wide and shallow; wider than the gripper opens, so it
# can only be pinched at its rim.
name: ashtray
description: Round glass ashtray, 11.6 cm across and 3 cm high, thick walls.
shape:
  type: cup
  bottom_radius: 0.052
  top_radius: 0.058
  height: 0.03
  wall: 0.007
  base: 0.008
density: 2500
friction: 0.7
color: [0.35, 0.55, 0.45]
