name: standup_soft
description: >-
  The iCub stands up from a chair, leaving the seat softly (thesis §3.4.2, Fig. 3.19): the
  seat contacts' forces are servoed to zero before they open, then their zero-acceleration
  tasks fade out, then the postures change.
duration: 3.0
dt: 0.01
robot:
  # Seated: shanks vertical, thighs 10° below the horizontal, trunk upright (hips and knees
  # at 80°), soles flat on the floor; the buttock points rest on the seat top below.
  # This iCub's shank and foot are 0.254 m high and its thigh 0.224 m long: knees at 90°
  # would put the buttocks 0.204 m high, a 0.28 m seat would need knees at 68°.
  joints: {l_hip_pitch: 1.396263, r_hip_pitch: 1.396263, l_knee: -1.396263, r_knee: -1.396263,
           l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
environment:
  objects:
    # behind the robot (+x); seat top at the buttock points' height, front edge 4 cm ahead of them
    - name: chair
      geometry: {kind: box, size: [0.30, 0.40, 0.23838]}
      pose: {position: [0.0891, 0.0, 0.11919]}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
    - {frames: [l_gluteal, r_gluteal], against: chair, mu: 1.5}
controller:
  backend: daqp
  # the buttock points are on the pelvis (one rigid body): their contact rows stay
  # consistent at the tolerance of the other experiments
  tolerance: 1.0e-10
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
    - {frames: [l_gluteal, r_gluteal], mu: 1.5}
# Eq. 2.50 has no zero: a weight the thesis starts or ends at 0 stands here for 1e-6, a
# thousandth of the postures' 1e-3. The schema's 1e-9 puts six to nine decades into
# 0.25 s, which concentrates the hand-over between two tasks into two or three steps.
tasks:
  - {name: sitting_posture, type: joint, kp: 10.0, weight: 1.0e-3}
  - name: standing_posture          # the legs of the bundled standing experiment
    type: joint
    kp: 10.0
    weight: 1.0e-6
    target: {l_hip_pitch: 0.0, r_hip_pitch: 0.0, l_knee: 0.0, r_knee: 0.0}
  - {name: spine, type: joint, joints: [torso_pitch, torso_roll, torso_yaw], kp: 10.0,
     weight: 1.0e-2}
  - name: com                       # the order to stand up at 0.2 s: above the middle of the feet
    type: com
    components: [x, y]
    kp: 10.0
    weight: {start_value: 1.0e-6, value: 1.0, at: 0.2, duration: 0.25}
    target: {above: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4]}
  # The seat contacts as tasks (§2.3.6.2): zero acceleration of the buttock points (no
  # effect while the contacts are closed, kp = kd = 0) and zero seat force (weight 0).
  - {name: l_seat_acceleration, type: frame, frame: l_gluteal, components: position,
     kp: 0.0, weight: 1.0}
  - {name: r_seat_acceleration, type: frame, frame: r_gluteal, components: position,
     kp: 0.0, weight: 1.0}
  - {name: l_seat_force, type: contact_force, contact: l_gluteal, weight: 0.0}
  - {name: r_seat_force, type: contact_force, contact: r_gluteal, weight: 0.0}
events:
  # The force tasks rise from the schema's zero (1e-9): they compete only with the
  # regularisation (ω0 = 1e-7), and at once at 1e-6 they would already shift the load
  # (a 7.1 N·m jump). The other zeros are 1e-6 (see the tasks): with 1e-9 the postures'
  # hand-over would jump by 2.3 N·m, more than a fifth of the abrupt removal's 8.1 N·m.
  - name: unload_seat
    when: {com_inside: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4]}
    do:
      - {weight: l_seat_force, value: 1.0, duration: 0.5}
      - {weight: r_seat_force, value: 1.0, duration: 0.5}
  - name: release_seat
    after: unload_seat
    delay: 0.5
    when: {time: 0.0}
    do:
      - {open: [l_gluteal, r_gluteal], where: both}
      - {weight: l_seat_acceleration, value: 1.0e-6, duration: 0.5}
      - {weight: r_seat_acceleration, value: 1.0e-6, duration: 0.5}
  - name: stand
    after: release_seat
    delay: 0.5
    when: {time: 0.0}
    do:
      - {weight: sitting_posture, value: 1.0e-6, duration: 0.25}
      - {weight: standing_posture, value: 1.0e-3, duration: 0.25}
outputs:
  metrics: [standup]
  plots: [torques, weights, contact_forces]
expect:
  qp_failures: {max: 0}
  time_to_stand: {max: 3.0}
  pelvis_height_error: {max: 0.02}
  final_com_margin: {min: 0.05}
  seat_force_at_release: {max: 1.0}
  seat_force_after_release: {max: 0.0}
  torque_ratio: {max: 1.0}
