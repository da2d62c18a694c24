# Gesture class -> robot action, with the lowest probability at which it fires.
# The five classes of the Summit XL project; RIGHT fired from 0.6, the others from 0.7.
# Class names are whatever the model was trained on; actions must be one of
# sk_tracking.core.actions.KNOWN_ACTIONS. Override with the launch arg `actions`.
mapping:
  GO:    {action: GO,    min_probability: 0.7}
  LEFT:  {action: LEFT,  min_probability: 0.7}
  RIGHT: {action: RIGHT, min_probability: 0.6}
  STOP:  {action: STOP,  min_probability: 0.7}
  BACK:  {action: BACK,  min_probability: 0.7}
