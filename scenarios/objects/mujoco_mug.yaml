# The mug of Debian's libmujoco-samples (Apache-2.0), a real mesh no one on the team made.
# It is installed by tools/setup.sh and read in place; it is not copied into this repository.
# The mesh is in centimetres with y up: scale 0.01 and turn y up into z up.
name: mujoco_mug
description: Mesh mug from libmujoco-samples (12.7k vertices, 5.5 mm wall), decomposed into boxes.
mesh:
  file: /usr/share/mujoco/model/mug/mug.obj
  scale: 0.01
  pose: {position: [0.0, 0.0, 0.0], orientation: [0.7071067811865476, 0.0, 0.0, 0.7071067811865476]}
  voxel: 0.003
density: 2000
friction: 0.8
color: [0.85, 0.45, 0.2]
# Semantic parts in the object frame (measured on the mesh: body r 4.47 cm, 7.19 cm high;
# handle along +x from the wall to x = 7.85 cm, z 1.6-6.2 cm, 1.45 cm wide).
parts:
  - {name: body, type: cylinder, center: [0.0, 0.0, 0.036], radius: 0.0447, half_height: 0.036}
  - {name: opening, type: cylinder, center: [0.0, 0.0, 0.0699], radius: 0.039, half_height: 0.005}
  - {name: handle, type: box, center: [0.0616, 0.0, 0.039], half_size: [0.0169, 0.0073, 0.023]}
action_region: {pour: opening, shake: body, handover: handle}
grasp_region:
  pour: {part: handle, margin: 0.01}
  shake: {part: handle, margin: 0.01}
  handover: {center: [-0.0112, 0.0, 0.036], half_size: [0.0435, 0.0547, 0.046]}
