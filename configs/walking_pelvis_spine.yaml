name: walking_pelvis_spine
description: The 0.5 m walk with spine and pelvis tasks that keep the upper body upright (§3.1.2, Figs. 3.6-3.7).
duration: 9.2
dt: 0.01
robot:
  # bent knees (a flat foot under an upright trunk): straight knees are singular for walking
  joints: {l_hip_pitch: 0.15, r_hip_pitch: 0.15, l_knee: -0.3, r_knee: -0.3,
           l_ankle_pitch: -0.15, r_ankle_pitch: -0.15,
           l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
controller:
  backend: daqp
  tolerance: 1.0e-10
  # the URDF lets the knees hyperextend to +0.40 rad: a stance knee would lock backwards
  position_limits: {l_knee: [-2.18166, -0.1], r_knee: [-2.18166, -0.1]}
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
outputs:
  metrics: [walking]
  plots: [torques, weights, com_zmp, contact_forces]
expect:
  qp_failures: {max: 0}
  goal_error: {max: 0.03}
  heading_error: {max: 0.05}
  pelvis_drop: {max: 0.05}
  stance_slide: {max: 0.005}
  apex_error: {max: 0.003}
  zmp_inside: {min: 0.99}
  qp_torque_ratio: {max: 1.000001}
tasks:
  - {name: posture, type: joint, kp: 10.0, weight: 1.0e-2}
  - {name: spine, type: joint, joints: [torso_pitch, torso_roll, torso_yaw], kp: 10.0, weight: 1.0e-1}
  - {name: pelvis, type: frame, frame: root_link, components: [z, rx, ry], kp: 10.0, weight: 1.0}
walking:
  goal: {forward: 0.5}
