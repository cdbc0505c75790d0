# The pour set-up: every field with its default (what `sagat rollout` uses without --task).
# World frame: z up, the table top is the plane z = 0, the robot stands at negative x.
task: pour
object_pose:                 # the object's base on the table; its handle points at the robot
  position: [0.0, 0.0, 0.0]
  orientation: [0.0, 0.0, 1.0, 0.0]
table: {center: [0.1, 0.0, 0.0], half_size: [0.6, 0.45, 0.0], thickness: 0.04, height: 0.75, friction: 0.8}
target:                      # the receptacle poured into (a wide static bowl)
  enabled: true
  pose: {position: [0.0, 0.26, 0.0]}
  shape: {type: cup, bottom_radius: 0.065, top_radius: 0.08, height: 0.06, wall: 0.004, base: 0.008}
  color: [0.85, 0.85, 0.8]
liquid:                      # proxy particles with the density of water
  particles: 300
  radius: 0.004
  density: 1000
  friction: 0.1
  restitution: 0.05
  linear_damping: 0.05
  angular_damping: 0.1
gripper:                     # parallel jaw, friction-limited
  grip_force: 60             # N per pad
  friction: 0.8              # pad-object Coulomb coefficient
  max_opening: 0.09          # m
  close_speed: 0.1           # m/s per pad
  pad_mass: 0.2              # kg
  torsion_radius: 0.005      # m
physics:
  time_step: 0.004166666666666667   # 240 Hz
  solver_iterations: 10
  particle_ccd: true
  contact_breaking_threshold: 0.001 # m, per world
  freeze_speed: 0.02         # m/s: liquid resting in the target this slow for
  freeze_time: 0.1           # s is made static (0 disables)
timing:
  settle: 0.5                # s of liquid settling before the gripper arrives
  close: 0.3                 # s for the fingers to close
  hold: 0.5                  # s after the trajectory
  blend: 1.0                 # s to blend a world-frame trajectory in from the grasp pose
  frame_rate: 30             # Hz of recorded frames
camera: ../cameras/pour.yaml # the head camera (PR2-like); paths are relative to this file
arm: ../robots/panda.yaml    # the arm that executes the task (its reach and joint limits); none: a floating hand
policy:                      # the task policy: a DMP fitted to the demonstration
  demo: ../demos/pour.csv    # synthetic kinaesthetic demonstration (sagat demo --task pour)
  grasp: ../grasps/blue_mug_handle.yaml    # the grasp it was taught from
  object: ../objects/blue_mug.yaml         # the training object
  frame: object              # object: the demonstrated motion of the object's action region,
                             # executed through the candidate's grasp; hand: the taught hand path
  kind: discrete
  basis: 30
  goal:                      # the hand's goal: the demonstration's end pose, above the target
    frame: target            # world | target (X_WT * goal) | start (added to the start pose)
    position: [-0.07, -0.12, 0.1875]
    orientation: [0.7071067811865476, 0.0, 0.7071067811865476, 0.0]
  duration: 0                # s; 0: the demonstration's (4 s)
success:                     # ground truth on the final frame (and status ok: no drop)
  min_in_target: 0.70        # fraction of the particles in the target, at least
  max_spilled: 0.10          # fraction on the table or the floor, at most
