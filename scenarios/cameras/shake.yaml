# The shake's head camera: the same PR2-like head, tilted towards the mug lifted 12 cm and
# shaken +-5 cm along y.
camera:
  width: 320
  height: 240
  near: 0.05
  far: 5.0
  look_at:
    eye: [-0.55, 0.0, 0.70]
    target: [0.0, 0.0, 0.12]
    up: [0, 0, 1]
