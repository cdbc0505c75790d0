# A pitcher with a handle (+x) and a trough spout opposite it (−x).
name: pitcher
description: Ceramic pitcher with a tall handle and a spout opposite it.
shape:
  type: cup
  bottom_radius: 0.044
  top_radius: 0.04
  height: 0.15
  wall: 0.004
  base: 0.008
  handle: {reach: 0.032, z_low: 0.035, z_high: 0.135, thickness: 0.012, width: 0.016}
  spout: {length: 0.03, width: 0.03, thickness: 0.003, wall_height: 0.01}
density: 2000
friction: 0.8
color: [0.95, 0.95, 0.9]
