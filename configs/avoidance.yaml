name: avoidance
description: >-
  Goal reaching among fixed obstacles (thesis §3.3.1, Figs. 3.12-3.13): the left hand reaches a
  target in front of the chest; two spheres block its straight path, the avoidance constraint
  (Eq. 2.7) bends it through the gap between them.
duration: 4.0
dt: 0.01
robot:
  joints: {l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
environment:
  objects:
    # the hand's straight path (palm from (-0.135, -0.215, 0.478) to the target) passes 4 cm
    # from the centre of the lower sphere, which leaves a 7.5 cm gap to the upper one
    - {name: lower_ball, geometry: {kind: sphere, radius: 0.03},
       pose: {position: [-0.1936, -0.1401, 0.4932]}, rgba: [0.8, 0.2, 0.2, 1.0]}
    - {name: upper_ball, geometry: {kind: sphere, radius: 0.03},
       pose: {position: [-0.1476, -0.1989, 0.6056]}, rgba: [0.8, 0.2, 0.2, 1.0]}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
controller:
  backend: daqp
  tolerance: 1.0e-10
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
  # the hand as a 3 cm sphere on the palm, 2 mm from each obstacle at least
  avoidance:
    - {name: hand_lower_ball, frame: l_hand_palm, radius: 0.03, obstacle: lower_ball, margin: 0.002}
    - {name: hand_upper_ball, frame: l_hand_palm, radius: 0.03, obstacle: upper_ball, margin: 0.002}
tasks:
  # ω_stand = 3e-2, not the thesis's 1e-1: at 1e-1 the posture holds the hand 1.9 cm off its
  # target (6.5 mm at 3e-2)
  - {name: standing, type: joint, kp: 10.0, weight: 3.0e-2}
  - {name: spine, type: joint, joints: [torso_pitch, torso_roll, torso_yaw], kp: 10.0, weight: 1.0}
  - {name: pelvis, type: frame, frame: root_link, components: pose, kp: 10.0, weight: 1.0}
  # fingers forward (−x), palm facing the body's midline (+y)
  - {name: hand, type: frame, frame: l_hand_palm, components: pose, kp: 10.0, weight: 1.0,
     target: {position: [-0.22, -0.1, 0.58], rpy: [1.5708, 0.0, 3.1416]}}
outputs:
  frames: [l_hand_palm]
  metrics: [avoidance]
  plots: [torques, weights, distances]
expect:
  qp_failures: {max: 0}
  final_hand_error: {max: 0.01}
  margin_violation: {max: 0.001}
  torque_ratio: {max: 1.0}
