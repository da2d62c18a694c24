"""Hand and body rules without a model: finger angles, postures, falls, arm poses and
the fingertip drawing game. Builds on sk_tracking.perception.landmark_detector."""
