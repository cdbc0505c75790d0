# A mug on the table (the libmujoco-samples mug, centimetres and y up, turned z up), its
# opening marked by a green cap, the pour target and 300 liquid particles above it.
# tests/rendering/test_scene.h builds the same scene in C++.
meshes:
  - name: table
    shape: box
    size: [1.2, 0.8, 0.04]
    position: [0.1, 0.0, -0.02]
    label: table
    color: [0.55, 0.40, 0.25]
  - name: mug
    file: /usr/share/mujoco/model/mug/mug.obj
    scale: 0.01
    position: [0.05, 0.10, 0.0]
    orientation: [0.7071067811865476, 0, 0, 0.7071067811865476]
    label: object
    color: [0.85, 0.85, 0.80]
  - name: mug opening
    shape: cylinder
    radius: 0.041
    height: 0.002
    position: [0.05, 0.10, 0.0715]
    label: action_region
    color: [0.1, 0.8, 0.25]
  - name: target
    shape: cylinder
    radius: 0.05
    height: 0.08
    position: [0.15, -0.15, 0.04]
    label: target
    color: [0.9, 0.55, 0.15]
particles:
  - radius: 0.005
    label: liquid
    color: [0.2, 0.45, 0.9]
    grid: {min: [0.13, -0.17, 0.09], max: [0.17, -0.13, 0.21], count: [5, 5, 12]}
