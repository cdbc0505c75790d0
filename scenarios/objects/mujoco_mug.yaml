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
