name: avoidance_board
description: >-
  Avoiding a moving board (thesis §3.3.2, Figs. 3.15-3.16): the board_soft experiment with the
  hands kept off the board by the avoidance constraint (Eq. 2.7), anticipation h3 = 0.1 s.
duration: 3.0
dt: 0.01
robot:
  # the hands in front of the robot, palms vertical and fingers forward, every palm point at z = 0.6
  joints: {l_shoulder_pitch: -0.25, l_shoulder_roll: 0.315, l_shoulder_yaw: 0.433, l_elbow: 1.2,
           l_wrist_prosup: -0.4, l_wrist_pitch: -0.3, l_wrist_yaw: -0.16,
           r_shoulder_pitch: -0.25, r_shoulder_roll: 0.315, r_shoulder_yaw: 0.433, r_elbow: 1.2,
           r_wrist_prosup: -0.4, r_wrist_pitch: -0.3, r_wrist_yaw: -0.16}
environment:
  objects:
    # the board of board_soft 1 cm lower: its top at z = 0.57 + position, 1.4 cm under the hands'
    # avoidance spheres at rest (4 mm in board_soft, within the reach of any h3 from the start),
    # sweeping 0.53-0.61 m: 1 cm above the hands' goals and 2.6 cm into the spheres at its peak
    - name: board
      joint: prismatic
      axis: [0.0, 0.0, 1.0]
      geometry: {kind: box, size: [0.12, 0.4, 0.02]}
      mass: 1.0
      pose: {position: [-0.25, 0.016, 0.56]}
      # Kp = 10 s⁻², Kd = 2 √Kp s⁻¹ per kilogram; the drive carries the board's weight
      drive: {kp: 10.0, kd: 6.3246, amplitude: 0.04, period: 3.0, gravity_compensation: true}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
    # eight hand points against the board: handle 1, palm, DH frame and handle 2 of each hand,
    # to show that none ever touches it
    - frames: [l_hand_handle1, l_hand_palm, l_hand_dh_frame, l_hand_handle2,
               r_hand_handle1, r_hand_palm, r_hand_dh_frame, r_hand_handle2]
      names: [board_l1, board_l2, board_l3, board_l4, board_r1, board_r2, board_r3, board_r4]
      against: board
      mu: 0.5
controller:
  backend: daqp
  tolerance: 1.0e-10
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
  # each hand as a 1.6 cm sphere on its palm (its four contact points within 1.5 cm), kept 2 mm
  # off the board; the board's position and velocity are observed, not its acceleration
  avoidance:
    - {name: l_hand_board, frame: l_hand_palm, radius: 0.016, obstacle: board, margin: 0.002,
       h3: 0.1, obstacle_acceleration: zero}
    - {name: r_hand_board, frame: r_hand_palm, radius: 0.016, obstacle: board, margin: 0.002,
       h3: 0.1, obstacle_acceleration: zero}
tasks:
  - {name: standing, type: joint, kp: 10.0, weight: 1.0e-4}
  - {name: spine, type: joint, joints: [torso_pitch, torso_roll, torso_yaw], kp: 10.0, weight: 1.0}
  - {name: pelvis, type: frame, frame: root_link, components: pose, kp: 10.0, weight: 1.0}
  - {name: l_hand, type: frame, frame: l_hand_palm, components: pose, kp: 10.0, weight: 1.0e-1}
  - {name: r_hand, type: frame, frame: r_hand_palm, components: pose, kp: 10.0, weight: 1.0e-1}
outputs:
  metrics: [board, avoidance]
  plots: [torques, weights, distances, board]
expect:
  qp_failures: {max: 0}
  margin_violation: {max: 0.001}
  obstacle_contact_force: {max: 0.0}
  hand_error_at_board_low: {max: 0.005}
  torque_ratio: {max: 1.0}
