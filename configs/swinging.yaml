name: swinging
description: The iCub swings its ZMP sideways by ZMP preview control, 2 cm at 1 Hz (appendix B.2.2).
duration: 5.0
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
  # CoM (x, y) by preview control of the ZMP (Eq. 2.44, H = 1.7 s, R = 1e-6)
  - name: swinging
    type: zmp_preview
    weight: 1.0
    reference: {kind: sinusoid, amplitude: 0.02, period: 1.0, axis: y}
  - {name: posture, type: joint, kp: 10.0, weight: 1.0e-4}
outputs:
  metrics: [swinging]
  plots: [torques, weights, com_zmp, contact_forces]
expect:
  qp_failures: {max: 0}
  root_drop: {max: 0.05}
  zmp_rms_x: {max: 0.005}
  zmp_rms_y: {max: 0.005}
  zmp_worst_margin: {min: 0.0}
  torque_ratio: {max: 1.0}
