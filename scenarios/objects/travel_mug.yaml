# The paper's travel mug (a novel object): tall, tapered, with a handle (procedural).
name: travel_mug
description: Tall dark-blue travel mug, widening upwards, with a long handle.
shape:
  type: cup
  bottom_radius: 0.034
  top_radius: 0.041
  height: 0.16
  wall: 0.004
  base: 0.008
  handle: {reach: 0.028, z_low: 0.05, z_high: 0.13, thickness: 0.012, width: 0.014}
density: 1200           # kg/m^3, plastic
friction: 0.8
color: [0.08, 0.12, 0.35]
