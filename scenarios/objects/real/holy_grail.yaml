# assimp's test chalice (assimp-testmodels, BSD-3-Clause), a Valve SMD model; scaled to 14 cm.
name: holy_grail
description: assimp test-model chalice (SMD), scaled to 14 cm.
mesh: {file: ../../meshes/assimp-testmodels/holy_grailref.smd, scale: 0.006}
density: 2000
color: [0.8, 0.7, 0.3]
