# The registry video's first 3.3 s, as it is, for operator_video_time.test: the man on the
# box raises both arms (the claim, with a 0.4 s hold, at frame 29) and the woman walks in
# from the right (frame 38).
video: ../.cache/media/sports2d_demo.mp4
segments:
  - {name: claim and a second person, class: '', from_s: 0.0, to_s: 3.3, play_s: 3.3}
