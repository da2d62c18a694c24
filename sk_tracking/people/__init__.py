"""Several people in one frame: finding and tracking them, and the operator who holds
control. Builds on sk_tracking.perception.landmark_detector."""
