# A wine glass: a flaring bowl on a stem and a round foot.
name: wine_glass
description: Wine glass, 8 cm bowl on an 8 cm stem with a 7 cm foot.
shape:
  type: cup
  bottom_radius: 0.022
  top_radius: 0.038
  height: 0.08
  wall: 0.002
  base: 0.004
  stem: {height: 0.08, radius: 0.004, foot_radius: 0.035, foot_thickness: 0.004}
density: 2500
friction: 0.7
color: [0.8, 0.85, 0.95]
