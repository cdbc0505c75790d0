# MORSE's gray cup (morse-simulator-data, BSD-3-Clause): handle a separate open tube through
# the wall. Modelled 17 cm tall; scaled by half.
name: morse_cup_gray
description: MORSE gray cup, handle a separate open tube; scaled 0.5 to 8.7 cm.
mesh: {file: ../../meshes/morse-simulator-data/kitchen_objects.blend, node: Cup_Gray, scale: 0.5}
density: 1000
color: [0.55, 0.55, 0.55]
