"""Training on landmarks MediaPipe found in real photos and video frames."""

import os

import body_samples
import cv2
import numpy as np
from media import SHARED_MEDIA, registry, shared

from sk_tracking.data.dataset import Dataset
from sk_tracking.learning.bundle import Bundle, load
from sk_tracking.learning.models_folder import models_dir
from sk_tracking.learning.training import train


def real_dataset(n_copies=25):
    shared('body')
    X, y, groups = body_samples.dataset_rows(SHARED_MEDIA, registry('sports2d_demo.mp4'), n_copies)
    return Dataset(X, y, body_samples.LAYOUT, groups, {}, '')


def test_models_trained_on_real_landmarks_tell_the_three_arm_poses_apart():
    ds = real_dataset()
    assert set(ds.y) == set(body_samples.CLASSES)
    result = train(ds, algorithms='lr,rc,rf', params={'rf': {'n_estimators': 20}})
    for name, r in result.results.items():
        assert r.accuracy > 0.9, (name, r.accuracy)
        for c in body_samples.CLASSES:
            assert r.recall[c] > 0.8, (name, c, r.recall)


def test_normalised_model_recognises_the_person_moved_and_further_away(tmp_path):
    """Trained on the photos as taken, tested on the same photos with the person
    shrunk and moved: the normalised pipeline keeps its answers."""
    ds = real_dataset()
    result = train(ds, algorithms='lr', features='normalised')
    data_dir = str(tmp_path)
    Bundle.from_training(result).save(os.path.join(models_dir(data_dir), 'arms'))
    model = load('arms', data_dir).model
    labels, paths = zip(*body_samples.photo_paths(SHARED_MEDIA))
    moved = np.array([body_samples.pose_row(body_samples.moved_person(cv2.imread(p), 0.75, (0.2, 0.2)))
                      for p in paths])
    assert list(model.predict(moved)) == list(labels)
