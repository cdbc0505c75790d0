# Minetest homedecor's drinking glass (minetest-mod-homedecor, CC-BY-SA-4.0); y up, scaled to
# 11 cm.
name: drinking_glass
description: Minetest homedecor drinking glass; scaled to 11 cm.
mesh: {file: ../../meshes/minetest-mod-homedecor/homedecor_3d_vessels_drink.obj, scale: 0.3}
density: 2400
color: [0.75, 0.9, 0.95]
