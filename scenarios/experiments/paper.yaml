# The paper's evaluation (Table I, rejection rates, d_h, one-shot efficiency) in simulation:
# the library learnt on the training mug only, evaluated on every novel object of the catalogue
# for pour, shake and handover. `sagat experiment --config scenarios/experiments/paper.yaml --out DIR`.
name: paper
library: ../libraries/blue_mug.json   # pour, shake and handover learnt on blue_mug (sagat learn, seed 1)
objects: novel                        # every catalogue object but the library's training object
tasks: [pour, shake, handover]
seeds: [1, 2, 3, 4, 5]     # replicates: each object x task from 5 scene seeds (fresh sample and selection each)
candidates:
  in_region: 16      # G* candidates per object and task: the set both arms choose from
  max_sample: 600    # the most candidates the sampler draws to find them
trials: 8            # perturbed trials per pick (every arm; a shared pick runs once)
random_orders: 200   # seeded permutations for the random-order cost
particle_scale: 1.0  # × the nominal particles (the training fill carried over by cavity capacity)
pictures: true       # a contact sheet of each pick's selection rollout
perturbations:       # drawn per trial, the same draw for both arms
  friction: [0.6, 1.0]     # μ between pads and object (nominal 0.8), uniform
  fill: [0.8, 1.0]         # × the nominal particle count, uniform
  position_noise_mm: 3     # grasp centre moved uniformly in a ball of this radius (grasp frame)
  rotation_noise_deg: 3    # grasp turned by a uniform angle up to this about a uniform axis
  target_offset_mm: 20     # pour target moved uniformly in a disc of this radius on the table
