# The paper's training object: a blue ceramic mug with a handle (procedural).
name: blue_mug
description: Blue ceramic mug with a handle; the training object of every library.
shape:
  type: cup
  radius: 0.04          # outer radius (m)
  height: 0.095         # base to rim (m)
  wall: 0.004
  base: 0.006
  handle: {reach: 0.03, z_low: 0.02, z_high: 0.075, thickness: 0.01, width: 0.012}
density: 2000           # kg/m^3, ceramic
friction: 0.8
color: [0.15, 0.35, 0.8]
