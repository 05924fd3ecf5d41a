name: avoidance_blocked
description: >-
  A blocked reach (thesis §3.3.1, Fig. 3.14): five spheres in a cross across the left hand's
  path; the avoidance constraint keeps the hand off them, and it gets stuck short of its target
  (reactive avoidance has no plan to go round).
duration: 4.0
dt: 0.01
robot:
  joints: {l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
environment:
  objects:
    # a cross of overlapping spheres centred on the hand's straight path, 55 % of the way,
    # across it (arms 5 cm from the centre, up/down and fore/aft): no gap for a 3 cm hand
    - {name: centre_ball, geometry: {kind: sphere, radius: 0.03},
       pose: {position: [-0.1845, -0.1518, 0.5314]}, rgba: [0.8, 0.2, 0.2, 1.0]}
    - {name: upper_ball, geometry: {kind: sphere, radius: 0.03},
       pose: {position: [-0.1674, -0.1735, 0.573]}, rgba: [0.8, 0.2, 0.2, 1.0]}
    - {name: lower_ball, geometry: {kind: sphere, radius: 0.03},
       pose: {position: [-0.2016, -0.13, 0.4897]}, rgba: [0.8, 0.2, 0.2, 1.0]}
    - {name: back_ball, geometry: {kind: sphere, radius: 0.03},
       pose: {position: [-0.1451, -0.1209, 0.5314]}, rgba: [0.8, 0.2, 0.2, 1.0]}
    - {name: front_ball, geometry: {kind: sphere, radius: 0.03},
       pose: {position: [-0.2239, -0.1826, 0.5314]}, rgba: [0.8, 0.2, 0.2, 1.0]}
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
    - {name: hand_centre_ball, frame: l_hand_palm, radius: 0.03, obstacle: centre_ball, margin: 0.002}
    - {name: hand_upper_ball, frame: l_hand_palm, radius: 0.03, obstacle: upper_ball, margin: 0.002}
    - {name: hand_lower_ball, frame: l_hand_palm, radius: 0.03, obstacle: lower_ball, margin: 0.002}
    - {name: hand_back_ball, frame: l_hand_palm, radius: 0.03, obstacle: back_ball, margin: 0.002}
    - {name: hand_front_ball, frame: l_hand_palm, radius: 0.03, obstacle: front_ball, margin: 0.002}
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
  # the hand stays stuck (final_hand_error, hand_min_error), which is the point: not a failure
  qp_failures: {max: 0}
  margin_violation: {max: 0.001}
  torque_ratio: {max: 1.0}
