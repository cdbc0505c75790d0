# A bottle: a straight body, a conical shoulder and a neck (procedural, revolved).
name: bottle
description: Glass bottle, 7 cm across, 13 cm body, shoulder and a 2.8 cm neck to 20 cm.
shape:
  type: cup
  radius: 0.035
  height: 0.13
  wall: 0.003
  base: 0.006
  neck: {shoulder: 0.03, radius: 0.014, height: 0.04}
density: 2500
friction: 0.7
color: [0.2, 0.5, 0.25]
