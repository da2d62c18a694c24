"""Pose classifiers: features, algorithms, training, model bundles and live detection.
Builds on sk_tracking.data."""
