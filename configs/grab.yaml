name: grab
description: >-
  The iCub grabs a 0.1 kg box from a table ahead and lifts it 0.15 m (thesis §3.1.3,
  Figs. 3.8-3.9): the hands reach two virtual handles, four ball-and-socket closures
  hold the box once both hands are within 5 mm of them, then the hands rise.
duration: 3.6
dt: 0.01
robot:
  # bent knees: with straight legs the pelvis height is nearly fixed by the feet (a
  # singular leg), as in the walking experiments
  joints: {l_hip_pitch: 0.15, r_hip_pitch: 0.15, l_knee: -0.3, r_knee: -0.3,
           l_ankle_pitch: -0.15, r_ankle_pitch: -0.15,
           l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
environment:
  objects:
    - name: table
      joint: fixed
      geometry: {kind: box, size: [0.34, 0.8, 0.04]}
      pose: {position: [-0.29, 0.0, 0.42]}  # top face at z = 0.44 m
    - name: box
      joint: free
      mass: 0.1
      geometry: {kind: box, size: [0.12, 0.22, 0.12]}
      pose: {position: [-0.19, 0.0, 0.50]}  # resting on the table, 0.19 m ahead
      rgba: [0.8, 0.35, 0.2, 1.0]
      frames:
        # a handle on each side face: where the palm goes (z along +y, the fingers
        # 17° below the horizontal), and its two points 3 cm apart along the fingers,
        # where the hand's handle points are held (the palm frame offset by ∓1.5 cm)
        box_l_handle: {position: [0.0, -0.11, 0.0], rpy: [1.570796, 0.291457, 3.141593]}
        box_r_handle: {position: [0.0, 0.11, 0.0], rpy: [1.570796, 0.291457, 3.141593]}
        box_l_handle1: {position: [0.014367, -0.11, 0.00431]}
        box_l_handle2: {position: [-0.014367, -0.11, -0.00431]}
        box_r_handle1: {position: [0.014367, 0.11, 0.00431]}
        box_r_handle2: {position: [-0.014367, 0.11, -0.00431]}
        # the bottom corners, resting on the table
        box_c1: {position: [0.06, 0.11, -0.06]}
        box_c2: {position: [0.06, -0.11, -0.06]}
        box_c3: {position: [-0.06, 0.11, -0.06]}
        box_c4: {position: [-0.06, -0.11, -0.06]}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
    - {frames: [box_c1, box_c2, box_c3, box_c4], against: table, mu: 1.0}
  closures:  # the grasp (§3.1.3): two ball-and-socket joints per hand
    - {name: l_hand_handle1, frame: l_hand_handle1, other_frame: box_l_handle1, enabled: false}
    - {name: l_hand_handle2, frame: l_hand_handle2, other_frame: box_l_handle2, enabled: false}
    - {name: r_hand_handle1, frame: r_hand_handle1, other_frame: box_r_handle1, enabled: false}
    - {name: r_hand_handle2, frame: r_hand_handle2, other_frame: box_r_handle2, enabled: false}
controller:
  backend: daqp
  tolerance: 1.0e-10
  # the URDF lets the knees hyperextend to +0.40 rad
  position_limits: {l_knee: [-2.18166, -0.1], r_knee: [-2.18166, -0.1]}
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
  # The controller holds each palm on its handle by one ball-and-socket closure (Eq. 2.10).
  # The simulator's two points per hand give six rows of which one per hand depends on
  # the others (the distance between two points of one body); as controller closures,
  # their targets differ as soon as hand and box turn at different rates: the QP was
  # infeasible from the step after the grasp (30 failed steps, divergence 0.3 s later).
  closures:
    - {name: l_grasp, frame: l_hand_palm, other_frame: box_l_handle, closed: false}
    - {name: r_grasp, frame: r_hand_palm, other_frame: box_r_handle, closed: false}
tasks:
  - {name: standing_posture, type: joint, kp: 10.0, weight: 1.0e-4}
  - {name: spine, type: joint, joints: [torso_pitch, torso_roll, torso_yaw], kp: 10.0, weight: 1.0e-2}
  - {name: pelvis, type: frame, frame: root_link, components: [z, rx, ry, rz], kp: 10.0, weight: 1.0}
  - {name: com, type: com, components: [x, y], kp: 10.0, weight: 1.0, target: {above: [l_sole, r_sole]}}
  # the hands: idle (ω = 0) until the order, then straight paths to the handles, Kp = 200
  - {name: l_hand, type: frame, frame: l_hand_palm, kp: 200.0, weight: 0.0}
  - {name: r_hand, type: frame, frame: r_hand_palm, kp: 200.0, weight: 0.0}
events:
  - name: reach
    when: {time: 0.5}
    do:
      - {weight: l_hand, value: 0.1, duration: 0.25}
      - {weight: r_hand, value: 0.1, duration: 0.25}
      - {goal: l_hand, target: {frame: box_l_handle, duration: 1.0}}
      - {goal: r_hand, target: {frame: box_r_handle, duration: 1.0}}
  - name: left_on_handle
    after: reach
    when: {distance: [l_hand_palm, box_l_handle], below: 0.005}
    do: [{set_flag: left_on_handle}]
  - name: grasp
    after: left_on_handle
    when: {distance: [r_hand_palm, box_r_handle], below: 0.005}
    do:
      - {close: [l_grasp, r_grasp], where: controller}
      - {close: [l_hand_handle1, l_hand_handle2, r_hand_handle1, r_hand_handle2], where: simulator}
  - name: lift
    after: grasp
    when: {time: 0.0}
    delay: 0.3
    do:
      - {goal: l_hand, target: {position: [0.0, 0.0, 0.15], relative: true, duration: 1.5}}
      - {goal: r_hand, target: {position: [0.0, 0.0, 0.15], relative: true, duration: 1.5}}
outputs:
  frames: [box, chest, l_hand_palm, r_hand_palm]
  metrics: [grab]
  plots: [torques, weights, contact_forces]
expect:
  qp_failures: {max: 0}
  box_lift: {min: 0.1}
  closure_violation: {max: 0.001}
  chest_tilt: {max: 0.35}
  root_height_change: {max: 0.01}
