# Hand gesture -> drone command (scripts/drone_control.py).
#
# mapping: gesture -> action (sk_tracking.core.actions.ActionMap). The gesture names are
# the drone rule set's (sk_tracking.rules.hand.ExtensionRules: which fingers are
# extended) or, with interpreter:=learned, the classes of the trained model.
# min_probability is the drone report's confidence threshold, 0.95; rules answer 1.0.
mapping:
  thumb: {action: TAKEOFF,   min_probability: 0.95}   # thumb only
  fist:  {action: LAND,      min_probability: 0.95}
  rock:  {action: EMERGENCY, min_probability: 0.95}   # index + pinky: motors off
  L:     {action: FLIP_L,    min_probability: 0.95}   # thumb + index
  pinky: {action: FLIP_R,    min_probability: 0.95}
  love:  {action: FLIP_F,    min_probability: 0.95}   # thumb + index + pinky
  call:  {action: FLIP_B,    min_probability: 0.95}   # thumb + pinky
  one:   {action: FORWARD,   min_probability: 0.95}
  two:   {action: BACKWARD,  min_probability: 0.95}
  four:  {action: UP,        min_probability: 0.95}
  three: {action: DOWN,      min_probability: 0.95}
  five:  {action: NONE,      min_probability: 0.95}   # open palm: hover (zero motion)

# commands: action -> what the drone gets. hold_frames: consecutive frames the gesture
# must be seen first. One-shot commands fire once per held gesture.
commands:
  TAKEOFF:   {type: empty, topic: takeoff, hold_frames: 5}
  LAND:      {type: empty, topic: land, hold_frames: 6}        # the report: more than 5 in a row
  EMERGENCY: {type: empty, topic: emergency, hold_frames: 10}
  FLIP_L:    {type: string, topic: flip, data: l, hold_frames: 5}
  FLIP_R:    {type: string, topic: flip, data: r, hold_frames: 5}
  FLIP_F:    {type: string, topic: flip, data: f, hold_frames: 5}
  FLIP_B:    {type: string, topic: flip, data: b, hold_frames: 5}
  FORWARD:   {type: twist, linear: [0.3, 0.0, 0.0], angular: [0.0, 0.0, 0.0], hold_frames: 2}
  BACKWARD:  {type: twist, linear: [-0.3, 0.0, 0.0], angular: [0.0, 0.0, 0.0], hold_frames: 2}
  UP:        {type: twist, linear: [0.0, 0.0, 0.3], angular: [0.0, 0.0, 0.0], hold_frames: 2}
  DOWN:      {type: twist, linear: [0.0, 0.0, -0.3], angular: [0.0, 0.0, 0.0], hold_frames: 2}
