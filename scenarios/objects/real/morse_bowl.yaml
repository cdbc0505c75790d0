# The bowl of MORSE's kitchen props (morse-simulator-data, BSD-3-Clause), one object of a Blender
# scene of twenty; fetched by tools/fetch_meshes.sh. Metres, z up, placed at its rest.
name: morse_bowl
description: MORSE kitchen bowl (Blender scene node "Bowl"), 17 cm across, 3.4 mm wall.
mesh: {file: ../../meshes/morse-simulator-data/kitchen_objects.blend, node: Bowl, units: m}
density: 2000
color: [0.9, 0.9, 0.85]
