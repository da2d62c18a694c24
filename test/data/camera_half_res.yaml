# A calibration of the demo video's camera at half its resolution (884x497 of 1768x994), in
# camera_calibration's format: the publisher scales it to the frames (the same aspect ratio).
# fx 800 px at 884 px wide is a 57.8 degree field of view (60 degrees would be 765.6 px).
image_width: 884
image_height: 497
camera_name: sports2d_half
camera_matrix:
  rows: 3
  cols: 3
  data: [800.0, 0.0, 442.0, 0.0, 800.0, 248.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [800.0, 0.0, 442.0, 0.0, 0.0, 800.0, 248.5, 0.0, 0.0, 0.0, 1.0, 0.0]
