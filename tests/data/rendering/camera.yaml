# The default head camera, written out: Kinect intrinsics scaled to 320 x 240, 0.70 m above
# the table top behind the workspace, looking down at the work area.
camera:
  width: 320
  height: 240
  fx: 262.5
  fy: 262.5
  cx: 159.5
  cy: 119.5
  near: 0.05
  far: 5.0
  look_at:
    eye: [-0.55, 0.0, 0.70]
    target: [0.12, 0.0, 0.0]
    up: [0, 0, 1]
