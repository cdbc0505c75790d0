# MORSE's blue cup (morse-simulator-data, BSD-3-Clause): the handle is a separate tube whose open
# ends are pushed into the wall. Modelled 18 cm tall; scaled by half to a mug's size.
name: morse_cup_blue
description: MORSE blue cup, handle a separate open tube; scaled 0.5 to 9 cm.
mesh: {file: ../../meshes/morse-simulator-data/kitchen_objects.blend, node: Cup_Blue, scale: 0.5}
density: 1000
color: [0.2, 0.35, 0.8]
