# The demo's performance (make demo): spans of the Sports2D video's own frames, played in
# order at the video's 30 frames/s, so that each pose lasts long enough to drive the base
# a path a person can see. Nothing here is synthetic: every frame is a real frame of the
# video, cropped to the person (roi); "person leaves" is the same video cropped to a
# region beside the person (trees and buildings, nobody in it). Spans come from the
# labelled spans of config/demo_labels.csv (which the model is trained on).
# Keys: sk_tracking/perception/performance.py. The planned path assumes config/demo_actions.yaml
# (UP -> GO, OUT -> LEFT, DOWN -> STOP) and config/robots/demo_husky.yaml (0.5 m/s,
# 1.5 rad/s): 1.5 m forward, a turn of about 120 deg left (the base starts turning a few frames late), 1.5 m forward, stop.
video: ../.cache/media/sports2d_demo.mp4
roi: [350, 0, 650, 500]
segments:
  - {name: arms down,     class: DOWN, from_s: 2.450, to_s: 3.400, play_s: 1.0, mode: pingpong}
  - {name: arms up,       class: UP,   from_s: 0.583, to_s: 1.000, play_s: 3.0, mode: pingpong}
  - {name: arms out,      class: OUT,  from_s: 1.033, to_s: 1.150, play_s: 1.4, mode: pingpong}
  - {name: arms up again, class: UP,   from_s: 1.733, to_s: 2.183, play_s: 3.0, mode: pingpong}
  - {name: arms down,     class: DOWN, from_s: 1.217, to_s: 1.517, play_s: 2.0, mode: pingpong}
  - {name: person leaves, class: '',   from_s: 2.450, to_s: 3.400, play_s: 1.5, mode: pingpong,
     roi: [1100, 0, 650, 500]}
