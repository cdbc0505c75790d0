# Bouncy's bucket (bouncy, GPL-2+): a body and a separate carrying handle shell; y up, scaled to
# 17 cm across.
name: bucket
description: Bouncy game bucket with a separate handle shell; scaled to 17 cm.
mesh: {file: ../../meshes/bouncy/bucket.obj, scale: 0.06}
density: 1000
color: [0.85, 0.3, 0.25]
