"""From pixels to landmarks: frame sources, MediaPipe, the landmark layout, drawing,
image geometry and replay in video time. Imports only sk_tracking.core."""
