name: decision_grab_far
description: >-
  Mission GetBox (thesis §4.2.1.1, Figs. 4.4 right and 4.5): the box is 1 m ahead of the
  seated iCub's pelvis; it gets up, walks to the table, grabs the box and lifts it. The
  rules of configs/decision/grab.yaml (those of decision_grab_near) elect the actions.
duration: 13.0
dt: 0.01
robot:
  # seated as in configs/standup.yaml
  joints: {l_hip_pitch: 1.396263, r_hip_pitch: 1.396263, l_knee: -1.396263, r_knee: -1.396263,
           l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
environment:
  objects:
    - name: chair
      geometry: {kind: box, size: [0.30, 0.40, 0.23838]}
      pose: {position: [0.0891, 0.0, 0.11919]}
    # decision_grab_near's table and box 0.57 m further ahead
    - name: table
      geometry: {kind: box, size: [0.30, 0.60, 0.545]}
      pose: {position: [-1.07, 0.0, 0.2725]}
      rgba: [0.45, 0.35, 0.25, 1.0]
    # 0.12 × 0.296 × 0.10 m box resting on the table, a handle on each side (±y). Its handle
    # frames are the hands' handle frames of a standing robot in a relaxed reach (shoulders
    # pitched −0.2 rad and rolled 0.3, elbows at 1.2, wrists straight): fingers forward,
    # palms on the box's sides. The model's right-hand handle frames are not the mirror of
    # the left ones: their points lie on the back of the hand, 3.2 cm out from the palm,
    # hence box_r1/r2 3.2 cm out from the box's side.
    - name: box
      joint: free
      mass: 0.1
      geometry: {kind: box, size: [0.12, 0.296, 0.10]}
      pose: {position: [-1.00, 0.0, 0.595]}
      rgba: [0.8, 0.2, 0.2, 1.0]
      frames:
        box_l1: {position: [0.0149, -0.1484, -0.0021], rpy: [1.8021, 0.0907, -3.0576]}
        box_l2: {position: [-0.0149, -0.1509, -0.0048], rpy: [1.8021, 0.0907, -3.0576]}
        box_l3: {position: [0.0506, -0.1610, 0.0048]}     # the wrist (l_hand's origin)
        box_r1: {position: [0.0168, 0.1795, 0.0052], rpy: [1.3395, 0.0907, 3.0576]}
        box_r2: {position: [-0.0129, 0.1820, 0.0025], rpy: [1.3395, 0.0907, 3.0576]}
        box_r3: {position: [0.0506, 0.1610, 0.0048]}
        box_c1: {position: [0.06, 0.148, -0.05]}
        box_c2: {position: [0.06, -0.148, -0.05]}
        box_c3: {position: [-0.06, -0.148, -0.05]}
        box_c4: {position: [-0.06, 0.148, -0.05]}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
    - {frames: [l_gluteal, r_gluteal], against: chair, mu: 1.5}
    - {frames: [box_c1, box_c2, box_c3, box_c4], against: table, mu: 0.8}
  closures:
    - {name: l_grasp1, frame: l_hand_handle1, other_frame: box_l1, enabled: false}
    - {name: l_grasp2, frame: l_hand_handle2, other_frame: box_l2, enabled: false}
    - {name: l_grasp3, frame: l_hand, other_frame: box_l3, enabled: false}
    - {name: r_grasp1, frame: r_hand_handle1, other_frame: box_r1, enabled: false}
    - {name: r_grasp2, frame: r_hand_handle2, other_frame: box_r2, enabled: false}
    - {name: r_grasp3, frame: r_hand, other_frame: box_r3, enabled: false}
controller:
  backend: daqp
  tolerance: 1.0e-8   # the two seat points (configs/standup.yaml)
  position_limits: {l_knee: [-2.18166, -0.1], r_knee: [-2.18166, -0.1]}
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
    - {frames: [l_gluteal, r_gluteal], mu: 1.5}
  # one weld per hand in the LQP; the simulator welds each hand with three ball-and-socket
  # points (the two handle points and the wrist, 1.6 cm off their line): with the handle
  # points alone the hand would turn freely about their line, the forearm's axis, which
  # the LQP's weld holds, and the wrist, driven against nothing, spins up within 0.3 s
  # (two position closures per hand in the LQP would repeat one row each)
  closures:
    - {name: l_grasp, frame: l_hand_handle1, other_frame: box_l1, kind: pose, closed: false}
    - {name: r_grasp, frame: r_hand_handle1, other_frame: box_r1, kind: pose, closed: false}
# every weight below but the spine's is set each step by the decision engine (ω = β δ*)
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
  - {name: getup_com, type: com, kp: 10.0, weight: 0.0}
  - {name: balance_com, type: com, components: [x, y], kp: 10.0, weight: 0.0}
  - {name: grab_l_hand, type: frame, frame: l_hand_handle1, kp: 200.0, weight: 0.0}
  - {name: grab_r_hand, type: frame, frame: r_hand_handle1, kp: 200.0, weight: 0.0}
  - {name: lift_l_hand, type: frame, frame: l_hand_handle1, kp: 200.0, weight: 0.0}
  - {name: lift_r_hand, type: frame, frame: r_hand_handle1, kp: 200.0, weight: 0.0}
walking:
  com_height: 0.477   # the standing posture's CoM above the soles
decision:
  rules: decision/grab.yaml
  mission: {GetBox: 1.0}
  chair: chair
  box: box
  grasp: {l_hand_handle1: box_l1, r_hand_handle1: box_r1}
outputs:
  metrics: [decision, mission]
  plots: [decision, weights, torques]
expect:
  qp_failures: {max: 0}
  box_rise: {min: 0.09}
