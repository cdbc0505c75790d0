# The handover's head camera: the same PR2-like head, tilted down towards the handover pose
# 35 cm in front of the robot at chest height (the object at (-0.20, 0, 0.30)), with the mug's
# start on the table still in view.
camera:
  width: 320
  height: 240
  near: 0.05
  far: 5.0
  look_at:
    eye: [-0.55, 0.0, 0.70]
    target: [-0.15, 0.0, 0.20]
    up: [0, 0, 1]
