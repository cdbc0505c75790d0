# MORSE's soup plate (morse-simulator-data, BSD-3-Clause). Modelled 34 cm across; scaled 0.6.
name: morse_soup_plate
description: MORSE soup plate, scaled 0.6 to 20 cm across.
mesh: {file: ../../meshes/morse-simulator-data/kitchen_objects.blend, node: SoupPlate, scale: 0.6}
density: 2000
color: [0.95, 0.95, 0.9]
