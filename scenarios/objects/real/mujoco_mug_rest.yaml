# The mug of Debian's libmujoco-samples (Apache-2.0), read in place, placed by its rest instead
# of the hand-written pose of ../mujoco_mug.yaml: centimetres, y up.
name: mujoco_mug_rest
description: MuJoCo sample mug, stood on its rest by sagat.
mesh: {file: /usr/share/mujoco/model/mug/mug.obj, units: cm}
density: 2000
friction: 0.8
color: [0.85, 0.45, 0.2]
