# Pinch of the blue mug's handle from outside: approach along -x of the mug, closing across
# the handle (y). The demonstrations were taught from this grasp.
id: handle_pinch
position: [0.07, 0.0, 0.0475]
orientation: [0.0, -0.7071067811865476, 0.0, 0.7071067811865476]
width: 0.04
