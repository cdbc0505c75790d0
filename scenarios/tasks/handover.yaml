# The handover set-up: take the mug by its body from above and carry it upright to a pose
# 35 cm in front of the robot at chest height, leaving the handle free for the receiver.
# A partial fill (100 particles) that must not spill.
# World frame: z up, the table top is the plane z = 0, the robot stands at negative x.
task: handover
object_pose:                 # the object's base on the table; its handle points at the robot
  position: [0.0, 0.0, 0.0]
  orientation: [0.0, 0.0, 1.0, 0.0]
table: {center: [0.1, 0.0, 0.0], half_size: [0.6, 0.45, 0.0], thickness: 0.04, height: 0.75, friction: 0.8}
target:                      # no receptacle in this task
  enabled: false
  pose: {position: [0.0, 0.26, 0.0]}
  shape: {type: cup, bottom_radius: 0.065, top_radius: 0.08, height: 0.06, wall: 0.004, base: 0.008}
  color: [0.85, 0.85, 0.8]
liquid:                      # proxy particles with the density of water
  particles: 100            # a partial fill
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
  contact_breaking_threshold: 0.001 # m, process-wide
timing:
  settle: 0.5                # s of liquid settling before the gripper arrives
  close: 0.3                 # s for the fingers to close
  hold: 0.5                  # s after the trajectory
  blend: 1.0                 # s to blend a world-frame trajectory in from the grasp pose
  frame_rate: 30             # Hz of recorded frames
camera: ../cameras/handover.yaml
arm: ../robots/panda.yaml    # the arm that executes the task (its reach and joint limits); none: a floating hand
policy:
  demo: ../demos/handover.csv  # synthetic (sagat demo --task handover)
  grasp: ../grasps/blue_mug_body_top.yaml
  object: ../objects/blue_mug.yaml
  frame: object              # object: the demonstrated motion of the object's action region,
                             # executed through the candidate's grasp; hand: the taught hand path
  kind: discrete
  basis: 30
  goal:                      # the hand at the handover pose (the mug upright at (-0.2, 0, 0.3))
    frame: world
    position: [-0.20, 0.0, 0.383]
    orientation: [1.0, 0.0, 0.0, 0.0]
  duration: 0
success:
  object_position: [-0.20, 0.0, 0.30]  # where the object's base should arrive (m)
  max_position_error: 0.05   # m, at most
  max_tilt_deg: 15           # the object's z axis from vertical at the end, at most
  stable_window: 0.5         # s at the end of the rollout over which the object must be still
  max_window_offset: 0.002   # m of in-hand motion over that window, at most
  max_window_angle_deg: 2    # of in-hand rotation over that window, at most
  min_clearance: 0.01        # m from the pads and palm to the receiver's part, at least
  max_left_source: 0.0       # fraction of the particles out of the mug at the end (no spill)
