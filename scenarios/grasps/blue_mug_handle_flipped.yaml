# The same handle pinch with the hand rolled 180 degrees about its approach axis. A trajectory
# taught from the upright grasp turns the mug upside down from this one.
id: handle_pinch_flipped
position: [0.07, 0.0, 0.0475]
orientation: [-0.7071067811865476, 0.0, 0.7071067811865476, 0.0]
width: 0.04
