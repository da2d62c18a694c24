"""Recorded datasets: the dataset CSV and metadata format (one reader), the writer, and
the recording schedule. Builds on sk_tracking.perception.landmark_detector and sk_tracking.core."""
