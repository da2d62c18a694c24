# The main job's gestures (make demo): classes recorded from the jumping-jack spans of
# the demo video (config/demo_labels.csv) -> base actions.
#   arms up       -> GO    (drive forward)
#   arms out      -> LEFT  (turn counter-clockwise, REP 103)
#   arms down     -> STOP
# Nobody in view, or a gesture below its probability, stops the base too.
mapping:
  UP:   {action: GO,   min_probability: 0.7}
  OUT:  {action: LEFT, min_probability: 0.6}
  DOWN: {action: STOP, min_probability: 0.7}
