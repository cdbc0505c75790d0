# Tachyon's goblet (tachyon-doc, BSD-3-Clause), an AC3D model whose faces all point inward;
# y up, scaled to 17.5 cm.
name: goblet
description: Tachyon goblet (AC3D), inside-out shell; scaled to 17.5 cm.
mesh: {file: ../../meshes/tachyon-doc/goblet.ac, scale: 0.1}
density: 2400
color: [0.7, 0.85, 0.9]
