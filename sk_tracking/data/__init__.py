"""Recorded datasets: the dataset CSV and metadata format (one reader), the writer, and
the recording schedule, labelled time spans. Builds on sk_tracking.perception.landmark_detector and sk_tracking.core."""
