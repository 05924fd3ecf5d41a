name: standing
description: The iCub stands on its two feet with a posture task (thesis appendix B.2.1).
duration: 3.0
dt: 0.01
robot:
  joints: {l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
controller:
  backend: daqp
  tolerance: 1.0e-10
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
tasks:
  - {name: posture, type: joint, kp: 10.0, weight: 1.0}
outputs:
  metrics: [standing]
expect:
  pelvis_displacement: {max: 0.005}
  weight_error: {max: 0.01}
  foot_slide: {max: 0.001}
  torque_ratio: {max: 1.0}
