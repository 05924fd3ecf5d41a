name: decision_door
description: >-
  Opening a door several times (thesis §4.2.1.2, Figs. 4.6-4.7): the standing iCub pushes a
  door on its hinge by the knob with the nearer hand as far as its arm goes, walks to the
  knob again and pushes again, three times, with the rules of configs/decision/door.yaml.
duration: 24.0
dt: 0.01
robot:
  # standing, as in decision_uncertainty, 15 cm to the left (−y): the knob ahead on the left
  root: {position: [-0.18, -0.15, 0.59]}
  joints: {l_hip_pitch: 0.25, r_hip_pitch: 0.25, l_knee: -0.3, r_knee: -0.3,
           l_ankle_pitch: -0.05, r_ankle_pitch: -0.05,
           l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
environment:
  objects:
    # a 0.6 m wide door, 1 m high, hinged on its right edge (seen from the robot) at
    # x = −0.45 m; its knob 8 cm from the free edge, 4 cm out on the robot's side, 0.6 m high,
    # x axis the way the door gives way (away from the robot); viscous hinge
    - name: door
      joint: revolute
      axis: [0.0, 0.0, 1.0]
      mass: 2.0
      damping: 1.0
      geometry: {kind: box, size: [0.03, 0.6, 1.0], frame: panel}
      pose: {position: [-0.45, 0.25, 0.5]}
      rgba: [0.55, 0.4, 0.25, 1.0]
      frames:
        panel: {position: [0.0, -0.3, 0.0]}
        knob: {position: [0.04, -0.52, 0.1], rpy: [0.0, 0.0, 3.141593]}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
  closures:
    - {name: l_knob, frame: l_hand_palm, other_frame: knob, enabled: false}
    - {name: r_knob, frame: r_hand_palm, other_frame: knob, enabled: false}
controller:
  backend: daqp
  tolerance: 1.0e-8
  position_limits: {l_knee: [-2.18166, -0.1], r_knee: [-2.18166, -0.1]}
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
  # a palm held on the knob: a ball-and-socket point, as in the simulator
  closures:
    - {name: l_knob, frame: l_hand_palm, other_frame: knob, closed: false}
    - {name: r_knob, frame: r_hand_palm, other_frame: knob, closed: false}
tasks:
  - {name: sitting_posture, type: joint, kp: 10.0, weight: 0.0}
  # knees bent as for walking (straight knees are singular), soles flat, trunk upright and
  # the CoM above the middle of the feet (hips 0.15, ankles −0.15 would put it 3.3 cm ahead)
  - name: standing_posture
    type: joint
    kp: 10.0
    weight: 0.0
    target: {l_hip_pitch: 0.25, r_hip_pitch: 0.25, l_knee: -0.3, r_knee: -0.3,
             l_ankle_pitch: -0.05, r_ankle_pitch: -0.05}
  - name: pelvis                    # upright, at the standing posture's height
    type: frame
    frame: root_link
    components: [z, rx, ry, rz]
    kp: 10.0
    weight: 0.0
    target: {position: [0.0, 0.0, 0.590], rpy: [0.0, 0.0, 0.0]}
  - {name: spine, type: joint, joints: [torso_pitch, torso_roll, torso_yaw], kp: 10.0,
     weight: 1.0e-2}
  - {name: balance_com, type: com, components: [x, y], kp: 10.0, weight: 0.0}
  - {name: push_l_hand, type: frame, frame: l_hand_palm, components: position, kp: 100.0,
     weight: 0.0}
  - {name: push_r_hand, type: frame, frame: r_hand_palm, components: position, kp: 100.0,
     weight: 0.0}
walking:
  com_height: 0.477   # the standing posture's CoM above the soles
decision:
  rules: decision/door.yaml
  mission: {OpenDoor: 1.0}
outputs:
  metrics: [decision, mission]
  plots: [decision, weights, torques]
expect:
  qp_failures: {max: 0}
  com_margin_min: {min: 0.0}
