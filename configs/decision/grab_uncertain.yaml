# The rules of configs/decision/grab.yaml with a reach too long (thesis §4.2.2): isNear
# holds the box near up to 38 cm from the feet, where the arms cannot get it; the
# corrective step is as long as the error (14.5 cm). Everything else is unchanged: Correct
# Position (a step toward the box when the hands stop short) makes up for the error.
#
# Desire = adequacy · opportunity (§4.1.2); per action the most desired goal is elected
# (Eq. 4.1) and its tasks weighted ω = β δ* (Eq. 4.2). The text extraction of Table 4.4
# lost its overlines (NOT); where the rule as printed contradicts the behaviour the thesis
# describes, the interpretation below is marked INTERPRETED and says why.
threshold: 0.5

percepts:
  # Table 4.2 lost its membership functions; these are ours.
  # Seated: knees bent, |l_knee| + |r_knee| of 2.0 rad or more (1; seated 2.79), 1.2 or less
  # (0; the standing posture's 0.6). Standing is the complement: the rise from the seat
  # hands over from GetUp and Sit to Stand and Balance as the knees open.
  isSitting: "LIN(1.2, dKnees, 2.0)"
  isStanding: "NOT isSitting"
  # The box within reach (Table 4.2: the distance robot/box from the middle of the feet).
  # WRONG ON PURPOSE: 1 up to 38 cm and 0 beyond 42 cm, where grab.yaml says 25 and 30 cm;
  # the arms of this iCub reach about 25 cm ahead of its feet.
  isNear: "LIN(0.42, dFeetBox, 0.38) AND isStanding"
  isFar: "NOT isNear"
  # The capture point (CoM + its velocity over ω₀, LIPM) 2 cm or more inside the support
  # polygon: the CoM can be stopped before the ZMP reaches the border (§4.2.3). A seated
  # robot rests on its seat and a walking one is balanced by its ZMP preview: both count as
  # balanced (INTERPRETED: without it "Recover Balance" would step from the chair).
  isWellBalanced: "isSitting OR isWalking OR LIN(0.0, dCapture, 0.02)"

goals:
  - name: to_keep_balance
    action: balance
    adequacy: 1
    opportunity: "NOT (isSitting OR isStepping OR isWalking)"
  - name: to_stand
    action: stand
    adequacy: 1
    opportunity: isStanding
  - name: to_sit
    action: sit
    adequacy: 1
    opportunity: isSitting
  - name: recover_balance
    action: make_step
    adequacy: 1
    opportunity: "isStepping OR NOT isWellBalanced"
    parameters: {toward: critical}
  - name: to_get_up
    action: get_up
    adequacy: "GetBox AND isFar"
    opportunity: isSitting
  # INTERPRETED: printed "GetBox AND NOT(isFar OR isWalking OR hasArrived)", opportunity
  # isSitting. The walk is wanted while the box is far or a walk is under way (its interest
  # must persist while the box comes near during the walk) and until it has arrived; it is
  # possible standing, not sitting.
  - name: to_walk
    action: walk
    adequacy: "GetBox AND (isFar OR isWalking) AND NOT hasArrived"
    opportunity: isStanding
    parameters: {toward: box, distance: 0.23}   # the feet 23 cm from it, as in the near case
  # INTERPRETED: printed "GetBox AND NOT(hasGrabbed OR (ProblemGrab AND isStepping AND
  # LIN(0.75, stepCompletion, 1)))". With a grab problem the hands wait for the corrective
  # step and reach again when it is three quarters done: the last AND is a NOT.
  - name: to_grab
    action: grab
    adequacy: >-
      GetBox AND NOT (hasGrabbed OR (ProblemGrab AND NOT (isStepping AND
      LIN(0.75, stepCompletion, 1))))
    # ADDED: "AND NOT isWalking" — the hands reach once a walk is over: a grasp closed in
    # the walk's last double support, the CoM still moving, drove a wrist into its stop
    # and made the LQP infeasible (the farther box of tests/experiments/test_decision.py)
    opportunity: "isNear AND NOT isWalking"
  - name: to_lift
    action: lift
    adequacy: GetBox
    opportunity: hasGrabbed
  - name: correct_position
    action: make_step
    adequacy: ProblemGrab
    opportunity: "NOT isWalking"
    parameters: {toward: box}

actions:
  balance:
    kind: balance
    tasks: {balance_com: 1.0}
    options: {com_task: balance_com}
  stand:
    kind: stand
    tasks: {standing_posture: 1.0e-3, pelvis: 1.0}
  sit:
    kind: sit
    tasks: {sitting_posture: 1.0e-3}
  get_up:
    kind: get_up
    tasks: {getup_com: 1.0}
    # the CoM above the feet, the seat left, then the CoM up to the standing posture's height
    options: {com_task: getup_com, seat_contacts: [l_gluteal, r_gluteal], margin: 0.0,
              height: 0.477, rise_time: 1.0}
  walk:
    kind: walk
    options: {walking_weight: 1.0, arrival: 0.05}
  make_step:
    kind: make_step
    options: {walking_weight: 1.0, length: 0.145}   # the box's distance beyond reach
  grab:
    kind: grab
    tasks: {grab_l_hand: 0.1, grab_r_hand: 0.1}
    options:
      hands: {grab_l_hand: box_l1, grab_r_hand: box_r1}
      closures: [l_grasp, r_grasp, l_grasp1, l_grasp2, l_grasp3, r_grasp1, r_grasp2, r_grasp3]
      reach: 0.005
      duration: 1.5
  lift:
    kind: lift
    tasks: {lift_l_hand: 0.1, lift_r_hand: 0.1}
    options: {hands: [lift_l_hand, lift_r_hand], height: 0.1, duration: 1.0}
