# The shake set-up: lift the mug 12 cm and shake it 5 times +-5 cm at 2 Hz sideways (y).
# A small fill (60 particles, about 1.5 cm deep) that must stay in the mug.
# World frame: z up, the table top is the plane z = 0, the robot stands at negative x.
task: shake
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
  particles: 60             # a small fill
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
camera: ../cameras/shake.yaml
arm: ../robots/panda.yaml    # the arm that executes the task (its reach and joint limits); none: a floating hand
policy:
  demo: ../demos/shake.csv   # synthetic (sagat demo --task shake)
  grasp: ../grasps/blue_mug_handle.yaml
  object: ../objects/blue_mug.yaml
  frame: object              # object: the demonstrated motion of the object's action region,
                             # executed through the candidate's grasp; hand: the taught hand path
  kind: discrete             # lift, 5 cycles and hold in one discrete DMP
  basis: 120                 # 2 Hz over 4.25 s needs many basis functions (~7 per cycle)
  goal:                      # lifted 12 cm above wherever the hand starts
    frame: start
    position: [0.0, 0.0, 0.12]
  duration: 0
success:
  max_left_source: 0.05      # fraction of the particles out of the mug at the end, at most
  max_in_hand_offset: 0.010  # m, the largest displacement in the hand, at most
  max_in_hand_angle_deg: 10  # the largest rotation in the hand, at most
  axis: [0.0, 1.0, 0.0]      # the shake direction in the world
  demo_amplitude: 0.05       # m, the demonstration's amplitude (half peak-to-peak)
  min_amplitude_ratio: 0.8   # the object's amplitude over the demonstration's, at least
  window: {start: 1.25, end: 3.5}  # s from the trajectory's start: the oscillation
