# LazPaint's Greek vase (lazpaint-qt5, GPL-3+): two handles are separate open shells beside the
# body. In model units (108 tall), y up; scaled to 16 cm and stood on its rest.
name: greek_vase
description: LazPaint Greek vase, three shells with open handles; scaled to 16 cm.
mesh: {file: ../../meshes/lazpaint-qt5/greek_vase.obj, scale: 0.0015}
density: 1800
color: [0.75, 0.4, 0.2]
