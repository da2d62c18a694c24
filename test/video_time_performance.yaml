# A short performance for video_time_lockstep.test: real frames of the registry video
# (arms down, arms up, arms out, arms up, arms down, nobody), about 3.4 s at 30 frames/s.
video: ../.cache/media/sports2d_demo.mp4
roi: [350, 0, 650, 500]
segments:
  - {name: still,    class: DOWN, from_s: 2.450, play_s: 0.3, mode: hold}
  - {name: up,       class: UP,   from_s: 0.583, to_s: 1.000, play_s: 1.2}
  - {name: out,      class: OUT,  from_s: 1.033, to_s: 1.150, play_s: 0.6}
  - {name: up again, class: UP,   from_s: 1.733, to_s: 2.183, play_s: 0.6}
  - {name: down,     class: DOWN, from_s: 1.217, to_s: 1.517, play_s: 0.4}
  - {name: nobody,   class: '',   from_s: 2.450, to_s: 3.400, play_s: 0.3, roi: [1100, 0, 650, 500]}
