# Top grasp of the blue mug's body: the hand comes down the mug's axis and the pads close
# across the body (y of the mug) just below the rim, 4 cm from the handle. The handover
# demonstration was taught from this grasp; it leaves the handle free for the receiver.
id: body_top
position: [0.0, 0.0, 0.083]
orientation: [0.0, 1.0, 0.0, 0.0]
width: 0.09
