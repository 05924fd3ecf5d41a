# Rules for opening a door several times (thesis §4.2.1.2, Figs. 4.6-4.7): mission
# OpenDoor. The robot pushes the door by its knob with the hand nearer to the knob as far
# as its arm goes, lets go, walks to a place by the knob, and pushes again — three times.
threshold: 0.5

percepts:
  isSitting: "LIN(1.2, dKnees, 2.0)"
  isStanding: "NOT isSitting"
  # the knob within reach of a standing robot: 1 at 26 cm or less from the middle of the
  # feet, 0 at 32 cm or more (the box's reach of configs/decision/grab.yaml)
  isNearKnob: "LIN(0.32, dFeetHandle, 0.26) AND isStanding"

goals:
  - name: to_keep_balance
    action: balance
    adequacy: 1
    opportunity: "NOT (isSitting OR isRepositioning)"
  - name: to_stand
    action: stand
    adequacy: 1
    opportunity: isStanding
  # a push goes on while the knob, pushed, goes out of reach
  - name: to_push
    action: push
    adequacy: "OpenDoor AND NOT hasPushed AND BELOW(pushesMade, 3)"
    opportunity: "(isNearKnob OR isPushing) AND NOT isRepositioning"
  # after a push the knob is out of reach, or the arm was: walk to it again (the walk's
  # interest persists while it is under way, as To Walk's)
  - name: to_reposition
    action: reposition
    adequacy: "OpenDoor AND (hasPushed OR isRepositioning) AND BELOW(pushesMade, 3)"
    opportunity: "isStanding AND NOT isPushing"
    parameters: {toward: knob, distance: 0.22}

actions:
  balance:
    kind: balance
    tasks: {balance_com: 1.0}
    options: {com_task: balance_com}
  stand:
    kind: stand
    tasks: {standing_posture: 1.0e-3, pelvis: 1.0}
  push:
    kind: push
    tasks: {push_l_hand: 0.1, push_r_hand: 0.1}
    options:
      hands: {push_l_hand: [l_knob], push_r_hand: [r_knob]}
      handle: knob
      reach: 0.005
      duration: 1.5
      depth: 0.05
      stall_speed: 0.01
      stall_time: 0.5
  reposition:
    kind: reposition
    options: {walking_weight: 1.0}
