# Motion class -> robot action, for scripts/motion_detector.py (launch arg `actions`).
# A motion fires once per performance, so each Gesture is one command; robot control
# keeps a movement action until its gesture timeout. Directions are the person's own.
mapping:
  swipe_left:  {action: LEFT,  min_probability: 0.8}
  swipe_right: {action: RIGHT, min_probability: 0.8}
  swipe_up:    {action: GO,    min_probability: 0.8}
  swipe_down:  {action: BACK,  min_probability: 0.8}
  circle_cw:   {action: STOP,  min_probability: 0.8}
  circle_ccw:  {action: STOP,  min_probability: 0.8}
  still:       {action: NONE,  min_probability: 0.0}
