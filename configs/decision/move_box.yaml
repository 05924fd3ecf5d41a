# Rules for moving a box across the table (thesis §4.2.3, Figs. 4.10-4.12): mission
# MoveBox. The goals of Table 4.4 that this mission needs (balance, stand, grab, the
# corrective step of Recover Balance), the move (carry, then put down) and the corrective
# drop of §4.2.3: "the associated corrective action is to drop the load (if present) and
# to step toward the critical direction". The same rules move the light and the heavy box.
threshold: 0.5

percepts:
  isSitting: "LIN(1.2, dKnees, 2.0)"
  isStanding: "NOT isSitting"
  # within reach of a standing robot (configs/decision/grab.yaml)
  isNear: "LIN(0.30, dFeetBox, 0.25) AND isStanding"
  # The equilibrium test of §4.2.3: is the capture point (the CoM of the robot and its load
  # plus the CoM's velocity over ω₀, LIPM after [Kajita2003]) far enough inside the feet's
  # polygon that the CoM can be stopped before the ZMP reaches the border, with a safety
  # margin? 1 from 5.4 cm inside, 0 at 4.6 cm (the CoM stands 6.5 cm from the toes'
  # border when balanced). A stepping robot is balanced by its ZMP preview, and for a
  # second after its step by the balance, which centres the CoM again (the preview puts the
  # model's CoM, with the box on the table, above the new feet: the robot's is 2 cm back).
  isWellBalanced: "isStepping OR BELOW(stepAge, 1.0) OR LIN(0.046, dCapture, 0.054)"

goals:
  - name: to_keep_balance
    action: balance
    adequacy: 1
    opportunity: "NOT (isSitting OR isStepping)"
  - name: to_stand
    action: stand
    adequacy: 1
    opportunity: isStanding
  - name: recover_balance
    action: make_step
    adequacy: 1
    opportunity: "isStepping OR NOT isWellBalanced"
    parameters: {toward: critical}
  # grab the box (again, after a drop) once the step is over, until it is in place
  - name: to_grab
    action: grab
    adequacy: "MoveBox AND NOT (hasGrabbed OR isPlaced)"
    opportunity: "isNear AND NOT isStepping"
  - name: to_carry
    action: carry
    adequacy: MoveBox
    opportunity: hasGrabbed
  - name: to_put_down
    action: release
    adequacy: "isPlaced AND hasCarried"
    opportunity: hasGrabbed
  - name: to_drop
    action: release
    adequacy: hasGrabbed
    opportunity: "NOT isWellBalanced"

actions:
  balance:
    kind: balance
    tasks: {balance_com: 1.0}
    options: {com_task: balance_com}
  stand:
    kind: stand
    tasks: {standing_posture: 1.0e-3, pelvis: 1.0}
  make_step:
    kind: make_step
    # The step and the drop wait 0.45 s: the load's weight passes from the table to the
    # hands within 20 ms and moves the CoM 1.8 cm forward for the 0.2 s the balance takes to
    # answer, and putting the box down moves it 2.6 cm back for 0.25 s. An imbalance that
    # lasts is the one the equilibrium test is for.
    options: {walking_weight: 1.0, length: 0.08, persist: 0.45}
  grab:
    kind: grab
    tasks: {grab_l_hand: 0.1, grab_r_hand: 0.1}
    options:
      hands: {grab_l_hand: box_l1, grab_r_hand: box_r1}
      closures: [l_grasp, r_grasp, l_grasp1, l_grasp2, l_grasp3, r_grasp1, r_grasp2, r_grasp3]
      reach: 0.005
      duration: 1.5
  carry:
    kind: carry
    tasks: {carry_l_hand: 0.1, carry_r_hand: 0.1}
    options:
      hands: [carry_l_hand, carry_r_hand]
      target: [-0.58, 0.0, 0.595]   # the box 15 cm further across the table
      clearance: 0.05
      durations: [1.0, 2.0, 1.0]
      tolerance: 0.02
  release:
    kind: release
    options:
      persist: 0.45
      closures: [l_grasp, r_grasp, l_grasp1, l_grasp2, l_grasp3, r_grasp1, r_grasp2, r_grasp3]
