"""Per-class probabilities of a fitted classifier, and each row's most probable class.

RidgeClassifier has no ``predict_proba``; its "probability" here is the softmax of its
``decision_function`` (scipy's). That is a monotone score in [0, 1], not a calibrated
probability: with one-vs-rest targets of ±1 a clean three-class answer scores about 0.79.
"""

from typing import Any, Tuple

import numpy as np
from scipy.special import softmax


def class_probabilities(model: Any, X: np.ndarray) -> np.ndarray:
    """Per-class probabilities of rows ``X``, columns in ``model.classes_`` order.

    Uses ``predict_proba`` where the model has it, else the softmax of
    ``decision_function`` (for a binary model, of ``[-d/2, d/2]``, i.e. the logistic of d).

    Args:
        model: a fitted scikit-learn classifier (or pipeline).
        X: (n, features) rows.

    Returns:
        (n, n_classes) array; each row sums to 1.
    """
    if hasattr(model, 'predict_proba'):
        return model.predict_proba(X)
    scores = np.asarray(model.decision_function(X), dtype=np.float64)
    if scores.ndim == 1:
        scores = np.column_stack((-scores / 2.0, scores / 2.0))
    return softmax(scores, axis=1)


def top_classes(model: Any, X: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """(names, probabilities): the most probable class of each row and its probability."""
    probs = class_probabilities(model, X)
    best = probs.argmax(axis=1)
    classes = np.asarray([str(c) for c in model.classes_])
    return classes[best], probs[np.arange(len(best)), best]
