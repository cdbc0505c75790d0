# The paper's glass (a novel object): a tumbler without a handle.
name: glass
description: Drinking glass, slightly wider at the top, thick base.
shape:
  type: cup
  bottom_radius: 0.03
  top_radius: 0.036
  height: 0.11
  wall: 0.003
  base: 0.008
density: 2500           # kg/m^3, soda-lime glass
friction: 0.7
color: [0.55, 0.75, 0.9]
