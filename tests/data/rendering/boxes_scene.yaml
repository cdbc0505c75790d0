# A tiny scene of procedural shapes only, with its own camera and a label-only cap.
camera:
  width: 160
  height: 120
  look_at: {eye: [-0.4, 0.0, 0.5], target: [0.1, 0.0, 0.0]}
meshes:
  - {name: table, shape: box, size: [1.2, 0.8, 0.04], position: [0.1, 0, -0.02], label: table, color: [0.55, 0.4, 0.25]}
  - {name: cube, shape: box, size: [0.08, 0.08, 0.08], position: [0.1, 0.05, 0.04], orientation: [0, 0, 0.3826834, 0.9238795], label: object, color: [0.8, 0.2, 0.2]}
  - {name: cap, shape: cylinder, radius: 0.03, height: 0.002, position: [0.1, 0.05, 0.081], label: action_region, color: [0.1, 0.8, 0.25], in_color: false}
  - {name: ball, shape: sphere, radius: 0.03, position: [0.2, -0.1, 0.03], label: 9, color: [0.9, 0.9, 0.2]}
particles:
  - radius: 0.006
    positions: [[0.0, -0.1, 0.05], [0.02, -0.1, 0.05], [0.04, -0.1, 0.05]]
