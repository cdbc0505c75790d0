# A small experiment for CI and a first look (about a minute on 2 cores): two objects, the
# pour, 6 candidates in G* and 3 perturbed trials per pick, half the particles.
name: quick
library: ../libraries/blue_mug.json
objects: [travel_mug, glass]
tasks: [pour]
seed: 1
candidates: {in_region: 6, max_sample: 200}
trials: 3
random_orders: 50
particle_scale: 0.5
pictures: true
perturbations:
  friction: [0.6, 1.0]
  fill: [0.8, 1.0]
  position_noise_mm: 3
  rotation_noise_deg: 3
  target_offset_mm: 20
