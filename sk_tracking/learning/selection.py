"""Which fitted candidate the trainer keeps: the cheapest of the equally good.

Accuracy on a few dozen test rows is noisy: one row is worth several points. The original
project kept the random forest; a plain "best score" keeps whichever candidate happened to
get one more row right, even when it costs ten times as much per frame as another. Here a
candidate is *equally good* when its score is within the best one's own noise, and among
the equally good the trainer keeps the one that costs least to run on a live frame.

- The noise is one standard error of the best candidate's score: of its cross-validation
  folds' mean when there are folds, else of its test accuracy as a proportion
  (``sqrt(p (1 - p) / n)``), and never less than one test row (``1 / n_test``).
- The cost is the median wall time of classifying **one** row, the way the detector calls
  the model on each frame (``predict_proba``, or ``decision_function`` for models without
  probabilities), measured on the test rows right after the fit.
- Costs within :data:`EQUAL_COST_RATIO` of the cheapest count as equal (timing noise must
  not decide): among them the higher score wins, then the candidate listed first.

``policy='best'`` keeps the old rule (highest score, first listed on ties) and still reports
the costs.
"""

import collections
import math
import statistics
import time

import numpy as np

#: Single-row classifications timed per candidate (after one untimed warm-up call).
PREDICT_REPEATS = 25

#: Costs within this factor of the cheapest equally good candidate's count as equal.
EQUAL_COST_RATIO = 1.25

#: The choice rules :func:`choose` knows.
POLICIES = ('cheapest', 'best')


Selection = collections.namedtuple('Selection', ['chosen', 'best', 'margin', 'candidates', 'policy', 'reason'])
Selection.__doc__ = """What :func:`choose` decided and why.

Attributes:
    chosen: the name kept.
    best: the name with the highest score (first listed on ties).
    margin: the noise allowance below the best score, in accuracy units.
    candidates: names whose score is within ``margin`` of the best, in listed order.
    policy: 'cheapest' or 'best'.
    reason: one line saying why ``chosen`` was kept, with scores and costs.
"""


def predict_cost_ms(model, X, repeats=PREDICT_REPEATS, clock=time.perf_counter):
    """The median wall time, in milliseconds, of classifying one row of ``X``.

    Rows are taken in turn (cycling when ``X`` has fewer than ``repeats``); one untimed
    call first, so a lazy first call does not count.
    """
    X = np.asarray(X)
    if len(X) == 0:
        raise ValueError('predict cost needs at least one row')
    score_one = model.predict_proba if hasattr(model, 'predict_proba') else model.decision_function
    score_one(X[:1])
    times = []
    for i in range(repeats):
        row = X[i % len(X):i % len(X) + 1]
        t0 = clock()
        score_one(row)
        times.append((clock() - t0) * 1000.0)
    return float(statistics.median(times))


def score_of(accuracy, cv_accuracy):
    """The score a candidate is ranked by: the folds' mean when there are folds."""
    return float(np.mean(cv_accuracy)) if cv_accuracy else float(accuracy)


def noise_margin(accuracy, cv_accuracy, n_test):
    """One standard error of a score, never less than one test row.

    Args:
        accuracy: the test accuracy in [0, 1].
        cv_accuracy: the per-fold accuracies, or None / empty.
        n_test: the number of test rows (>= 1).
    """
    if n_test < 1:
        raise ValueError('the noise margin needs at least one test row, got %d' % n_test)
    if cv_accuracy and len(cv_accuracy) >= 2:
        se = float(np.std(cv_accuracy, ddof=1)) / math.sqrt(len(cv_accuracy))
    else:
        p = float(accuracy)
        se = math.sqrt(max(p * (1.0 - p), 0.0) / n_test)
    return max(se, 1.0 / n_test)


def choose(scores, margins, costs, policy='cheapest'):
    """The candidate to keep.

    Args:
        scores: OrderedDict name -> score (listed order breaks ties).
        margins: dict name -> :func:`noise_margin` of that name's score.
        costs: dict name -> per-row cost in ms (:func:`predict_cost_ms`).
        policy: one of :data:`POLICIES`.

    Returns:
        a :class:`Selection`.
    """
    if policy not in POLICIES:
        raise ValueError('selection policy must be one of %s, got %r' % (', '.join(POLICIES), policy))
    if not scores:
        raise ValueError('no candidates to choose from')
    names = list(scores)
    best = max(names, key=lambda n: scores[n])  # max keeps the first of equal scores
    margin = margins[best]
    floor = scores[best] - margin - 1e-12
    candidates = [n for n in names if scores[n] >= floor]
    if policy == 'best':
        return Selection(best, best, margin, candidates, policy,
                         '%s has the highest score (%.3f, %.2f ms per frame); policy best' % (
                             best, scores[best], costs[best]))
    cheapest_cost = min(costs[n] for n in candidates)
    cheap = [n for n in candidates if costs[n] <= cheapest_cost * EQUAL_COST_RATIO]
    chosen = max(cheap, key=lambda n: scores[n])
    if chosen == best:
        others = [n for n in candidates if n != best]
        reason = '%s has the highest score (%.3f) and is the cheapest %s(%.2f ms per frame)' % (
            best, scores[best], 'of %d within one standard error ' % len(candidates) if others else '',
            costs[best])
    else:
        reason = ('%s (%.3f, %.2f ms per frame) is within one standard error (%.3f) of the best, %s '
                  '(%.3f, %.2f ms), and %.1fx cheaper' % (
                      chosen, scores[chosen], costs[chosen], margin, best, scores[best], costs[best],
                      costs[best] / max(costs[chosen], 1e-9)))
    return Selection(chosen, best, margin, candidates, policy, reason)
