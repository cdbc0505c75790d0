# Minetest homedecor's two copper saucepans (minetest-mod-homedecor, CC-BY-SA-4.0), one mesh:
# handles are separate shells with open ends; y up, scaled 0.5.
name: copper_pans
description: Minetest homedecor pair of saucepans with open-ended handle shells; scaled 0.5.
mesh: {file: ../../meshes/minetest-mod-homedecor/homedecor_copper_pans.obj, scale: 0.5}
density: 2000
color: [0.8, 0.45, 0.25]
