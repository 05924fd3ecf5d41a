name: transitions_hierarchical
description: >-
  Transitions in the task set, hierarchical strategy (thesis §3.4.1, Figs. 3.17-3.18): the
  sequence of transitions_weighted with the thesis's priority levels, each change of
  importance at once (a level is an integer).
duration: 10.5
dt: 0.01
robot:
  # bent knees: with straight legs the pelvis height is nearly fixed by the feet (a
  # singular leg), as in the walking experiments; bent 0.5 rad, as the pelvis moves back to
  # keep the CoM over the feet while the hands reach forward the knees unbend, and from
  # 0.3 rad they met their limit (-0.1 rad) with the palms still 14 mm short of the handles
  joints: {l_hip_pitch: 0.25, r_hip_pitch: 0.25, l_knee: -0.5, r_knee: -0.5,
           l_ankle_pitch: -0.25, r_ankle_pitch: -0.25,
           l_shoulder_roll: 0.4, r_shoulder_roll: 0.4, l_elbow: 0.5, r_elbow: 0.5}
environment:
  objects:
    - name: table
      joint: fixed
      geometry: {kind: box, size: [0.40, 0.9, 0.04]}
      pose: {position: [-0.268, 0.0, 0.42]}  # top face at z = 0.44 m
      frames:
        # where the box is put: the left place mirrored (box centre, box resting on the top)
        box_target: {position: [0.07, 0.082, 0.08], rpy: [0.0, 0.0, -0.4]}
    - name: box
      joint: free
      mass: 0.1
      geometry: {kind: box, size: [0.12, 0.22, 0.12]}
      # on the left, 0.21 m from the torso's axis and turned 0.4 rad towards it
      pose: {position: [-0.198, -0.082, 0.50], rpy: [0.0, 0.0, 0.4]}
      rgba: [0.8, 0.35, 0.2, 1.0]
      frames:
        # the handles: where each palm goes, turned as the palm is with the arms' joints
        # mid-range and the box 0.2 m ahead at 0.53 m (the wrists turn ±0.44 rad only),
        # and the points where the hand's two handle points and its wrist are held
        box_l_handle: {position: [0.0, -0.11, 0.0], rpy: [2.5495, 0.3329, 2.814]}
        box_l_handle1: {position: [0.013423, -0.114561, 0.004902]}
        box_l_handle2: {position: [-0.013423, -0.105439, -0.004902]}
        box_l_wrist: {position: [0.037761, -0.132264, 0.028887]}
        box_r_handle: {position: [0.0, 0.11, 0.0], rpy: [0.6684, 0.4247, -2.8657]}
        box_r_handle1: {position: [0.013151, 0.113723, 0.006181]}
        box_r_handle2: {position: [-0.013151, 0.106277, -0.006181]}
        box_r_wrist: {position: [0.051515, 0.114279, 0.009161]}
        # the bottom corners, resting on the table
        box_c1: {position: [0.06, 0.11, -0.06]}
        box_c2: {position: [0.06, -0.11, -0.06]}
        box_c3: {position: [-0.06, 0.11, -0.06]}
        box_c4: {position: [-0.06, -0.11, -0.06]}
simulation:
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], against: floor, mu: 1.5}
    - {frames: [box_c1, box_c2, box_c3, box_c4], against: table, mu: 1.0}
  # The grasp: the two ball-and-socket joints per hand of the grab experiment leave each
  # hand free to turn about the line through its two points; with the hands' task gone
  # (here, while the box is carried) the controller must know the hand as welded to the
  # box, so a third point per hand, the wrist, 1.6 cm off that line, locks the turn.
  closures:
    - {name: l_hand_handle1, frame: l_hand_handle1, other_frame: box_l_handle1, enabled: false}
    - {name: l_hand_handle2, frame: l_hand_handle2, other_frame: box_l_handle2, enabled: false}
    - {name: l_hand_wrist, frame: l_hand, other_frame: box_l_wrist, enabled: false}
    - {name: r_hand_handle1, frame: r_hand_handle1, other_frame: box_r_handle1, enabled: false}
    - {name: r_hand_handle2, frame: r_hand_handle2, other_frame: box_r_handle2, enabled: false}
    - {name: r_hand_wrist, frame: r_hand, other_frame: box_r_wrist, enabled: false}
controller:
  strategy: hierarchical
  backend: daqp
  tolerance: 1.0e-10
  # the URDF lets the knees hyperextend to +0.40 rad
  position_limits: {l_knee: [-2.18166, -0.1], r_knee: [-2.18166, -0.1]}
  contacts:
    - {frames: [lf1, lf2, lf3, lf4, rf1, rf2, rf3, rf4], mu: 1.5}
  closures:  # each palm welded to its handle (Eq. 2.10), as the three points hold it
    - {name: l_grasp, frame: l_hand_palm, other_frame: box_l_handle, kind: pose, closed: false}
    - {name: r_grasp, frame: r_hand_palm, other_frame: box_r_handle, kind: pose, closed: false}
tasks:
  # importances (ω | level): the levels here (solved in ascending order), the weights in
  # transitions_weighted; one task per level but the first, so weights play no part
  - {name: standing_posture, type: joint, kp: 10.0, level: 4}
  - {name: pelvis, type: frame, frame: root_link, components: [z, rx, ry, rz], kp: 10.0, level: 0}
  - {name: com, type: com, components: [x, y], kp: 10.0, level: 0, target: {above: [l_sole, r_sole]}}
  - {name: spine, type: joint, joints: [torso_pitch, torso_roll, torso_yaw], kp: 10.0, level: 1}
  - {name: l_hand, type: frame, frame: l_hand_palm, kp: 200.0, level: 1, active: false}
  - {name: r_hand, type: frame, frame: r_hand_palm, kp: 200.0, level: 1, active: false}
  - {name: box, type: frame, frame: box, kp: 200.0, level: 3, active: false}
events:
  - name: bend  # spine (→ 3), hands on (1), straight paths to the handles
    when: {time: 0.5}
    do:
      - {level: spine, value: 3}
      - {activate: l_hand}
      - {activate: r_hand}
      - {goal: l_hand, target: {frame: box_l_handle, duration: 1.5}}
      - {goal: r_hand, target: {frame: box_r_handle, duration: 1.5}}
  - name: left_on_handle
    after: bend
    when: {distance: [l_hand_palm, box_l_handle], below: 0.005}
    do: [{set_flag: left_on_handle}]
  - name: grasp  # both hands within 5 mm, then 0.2 s to settle: the closures switch on
    after: left_on_handle
    when: {distance: [r_hand_palm, box_r_handle], below: 0.005}
    delay: 0.2
    do:
      - {close: [l_grasp, r_grasp], where: controller}
      - {close: [l_hand_handle1, l_hand_handle2, l_hand_wrist, r_hand_handle1, r_hand_handle2,
                 r_hand_wrist], where: simulator}
  - name: hold  # the box task on (3) holds the box where the hands hold it
    after: grasp
    when: {time: 0.0}
    delay: 0.2
    do:
      - {activate: box}
      - {goal: box, target: {position: [0.0, 0.0, 0.0], relative: true}}
  - name: straighten  # hands deleted, spine (→ 1), the box to the chest
    after: hold
    when: {time: 0.0}
    delay: 0.2
    do:
      - {deactivate: l_hand}
      - {deactivate: r_hand}
      - {level: spine, value: 1}
      - {goal: box, target: {position: [-0.21, 0.0, 0.56], rpy: [0.0, 0.0, 0.0], duration: 1.5}}
  - name: drop  # after a moment at the chest: spine (→ 3), box (→ 1), to the right place
    after: straighten
    when: {time: 0.0}
    delay: 2.5
    do:
      - {level: spine, value: 3}
      - {level: box, value: 1}
      - {goal: box, target: {frame: box_target, position: [0.0, 0.0, 0.003], duration: 1.5}}
  - name: release  # the hands on (1) hold where they are, the box task goes
    after: drop
    when: {time: 0.0}
    delay: 2.0
    do:
      - {activate: l_hand}
      - {activate: r_hand}
      - {goal: l_hand, target: {position: [0.0, 0.0, 0.0], relative: true}}
      - {goal: r_hand, target: {position: [0.0, 0.0, 0.0], relative: true}}
      - {deactivate: box}
  - name: open  # the closures open (controller and simulator), the hands move away
    after: release
    when: {time: 0.0}
    delay: 1.0
    do:
      - {open: [l_grasp, r_grasp], where: controller}
      - {open: [l_hand_handle1, l_hand_handle2, l_hand_wrist, r_hand_handle1, r_hand_handle2,
                r_hand_wrist], where: simulator}
      - {goal: l_hand, target: {position: [0.0, -0.05, 0.03], relative: true, duration: 0.5}}
      - {goal: r_hand, target: {position: [0.0, 0.05, 0.03], relative: true, duration: 0.5}}
  - name: idle  # spine (→ 1), hands off
    after: open
    when: {time: 0.0}
    delay: 0.7
    do:
      - {level: spine, value: 1}
      - {deactivate: l_hand}
      - {deactivate: r_hand}
outputs:
  frames: [box, chest, l_hand_palm, r_hand_palm]
  metrics: [grab]
  plots: [torques, weights, contact_forces]
expect:
  qp_failures: {max: 0}
  box_target_error: {max: 0.02}
  box_final_speed: {max: 0.01}
  closure_violation: {max: 0.001}
  root_height_change: {max: 0.02}
