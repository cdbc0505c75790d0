# The paper's measuring spoon (a novel object): a shallow round bowl with a flat bar handle
# along +x at the rim. The base is thick and the bar thin so that the empty spoon stands on
# its bowl (its centre of mass stays over the base).
name: measuring_spoon
description: Magenta measuring spoon, a 2.4 cm bowl with an 8 cm flat handle.
shape:
  type: cup
  radius: 0.024
  height: 0.016
  wall: 0.002
  base: 0.005
  bar: {length: 0.08, width: 0.012, thickness: 0.003}
density: 1400           # kg/m^3, plastic
friction: 0.8
color: [0.85, 0.1, 0.55]
