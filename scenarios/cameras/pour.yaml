# The pour's head camera: a PR2-like head (Kinect intrinsics scaled to 320 x 240) 0.70 m above
# the table top behind the robot, looking down at the work area: the mug, its lift and tilt,
# and the target bowl at y = 0.26 m. This is rendering::DefaultCameraPose().
camera:
  width: 320
  height: 240
  near: 0.05
  far: 5.0
  look_at:
    eye: [-0.55, 0.0, 0.70]
    target: [0.12, 0.0, 0.0]
    up: [0, 0, 1]
