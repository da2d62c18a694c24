"""The classifiers a pose or motion model can be: a registry of algorithms, their parameters,
and the pipeline (features, scaler, classifier) every model is.

The original project fitted four scikit-learn pipelines (logistic regression, ridge, random
forest, gradient boosting) on a 70/30 split with ``random_state=1234``; those four stay the
default, with an MLP beside them. :data:`ALGORITHMS` is complete at import."""

import collections

from sk_tracking.core.errors import ModelError

#: The original project's split.
DEFAULT_TEST_SIZE = 0.3
DEFAULT_RANDOM_STATE = 1234

#: Feature kinds (see ``sk_tracking.learning.features.FEATURES``; listed here so that importing
#: this module does not import scikit-learn).
FEATURE_KINDS = ('normalised', 'raw')

#: Algorithms in the order the original project listed them.
DEFAULT_ALGORITHMS = ('lr', 'rc', 'rf', 'gb')


class TrainingError(ModelError):
    """Training cannot go ahead (too few rows or classes, unknown algorithm)."""


#: Random states and seeds are 32-bit unsigned integers (numpy's legacy seeding, which
#: scikit-learn uses, refuses anything else with a ValueError deep inside a fit).
MAX_RANDOM_STATE = 2 ** 32 - 1


def check_random_state(value, name='random state'):
    """``value`` as an int when it is a whole number in [0, 2**32 - 1].

    Raises:
        TrainingError: naming ``name`` for a bool, a non-integer or a number out of range.
    """
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= MAX_RANDOM_STATE:
        shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + '...'
        raise TrainingError('%s must be a whole number in [0, %d], got %s' % (name, MAX_RANDOM_STATE, shown))
    return int(value)


def _lr(random_state, **params):
    from sklearn.linear_model import LogisticRegression
    return LogisticRegression(max_iter=params.pop('max_iter', 1000), random_state=random_state, **params)


def _rc(random_state, **params):
    from sklearn.linear_model import RidgeClassifier
    return RidgeClassifier(random_state=random_state, **params)


def _rf(random_state, **params):
    from sklearn.ensemble import RandomForestClassifier
    return RandomForestClassifier(random_state=random_state, **params)


def _gb(random_state, **params):
    from sklearn.ensemble import GradientBoostingClassifier
    return GradientBoostingClassifier(random_state=random_state, **params)


def _mlp(random_state, **params):
    # Stands in for the drone report's 1-D CNN over the 21 hand landmarks: a small dense
    # network on the normalised features (also offered to motion training).
    from sklearn.neural_network import MLPClassifier
    params.setdefault('hidden_layer_sizes', (64, 32))
    params.setdefault('max_iter', 800)
    return MLPClassifier(random_state=random_state, **params)


#: name -> factory(random_state, **params) returning an unfitted classifier. Complete at
#: import (``sk_tracking.learning.bundle.TRUSTED_TYPES`` trusts what each of them produces).
ALGORITHMS = collections.OrderedDict([('lr', _lr), ('rc', _rc), ('rf', _rf), ('gb', _gb), ('mlp', _mlp)])

#: name -> description, for ``--help`` and reports.
ALGORITHM_NAMES = {
    'lr': 'LogisticRegression',
    'rc': 'RidgeClassifier',
    'rf': 'RandomForestClassifier',
    'gb': 'GradientBoostingClassifier',
    'mlp': 'MLPClassifier',
}


def register_algorithm(name, factory, description=''):
    """Adds a classifier to :data:`ALGORITHMS` (e.g. ``mlp``).

    Args:
        name: short name used on the command line and in reports.
        factory: callable(random_state, **params) -> unfitted scikit-learn classifier.
        description: a human-readable name.

    For experiments and tests: the package's own algorithms are all listed in
    :data:`ALGORITHMS` above. The bundle loader trusts only the types in
    ``sk_tracking.learning.bundle.TRUSTED_TYPES`` (fixed at import), so a bundle of a classifier
    whose types are not there is refused when loaded.
    """
    ALGORITHMS[name] = factory
    ALGORITHM_NAMES[name] = description or name


def parse_algorithms(value):
    """A tuple of algorithm names from ``"lr,rf"`` or a sequence.

    Raises:
        TrainingError: on an empty list or an unknown name.
    """
    names = [v.strip() for v in value.split(',')] if isinstance(value, str) else [str(v) for v in value]
    names = [n for n in names if n]
    if not names:
        raise TrainingError('no algorithms given: choose from %s' % ', '.join(ALGORITHMS))
    unknown = [n for n in names if n not in ALGORITHMS]
    if unknown:
        raise TrainingError('unknown algorithm %s: choose from %s' % (', '.join(unknown), ', '.join(ALGORITHMS)))
    return tuple(dict.fromkeys(names))


def make_pipeline(algorithm, layout, features='normalised', random_state=DEFAULT_RANDOM_STATE, **params):
    """The report's pipeline (StandardScaler then the classifier), after the features step.

    Args:
        algorithm: a key of :data:`ALGORITHMS`.
        layout: the Layout of the input rows.
        features: 'normalised' or 'raw' (see ``sk_tracking.learning.features``).
        random_state: seed for the classifier (where it has one).
        params: passed to the classifier factory.
    """
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import StandardScaler

    from sk_tracking.learning.features import make_features
    if algorithm not in ALGORITHMS:
        raise TrainingError('unknown algorithm %s: choose from %s' % (algorithm, ', '.join(ALGORITHMS)))
    return Pipeline([
        ('features', make_features(features, layout.parts)),
        ('scale', StandardScaler()),
        ('clf', ALGORITHMS[algorithm](random_state, **params)),
    ])


def check_params(algorithms, params, random_state=DEFAULT_RANDOM_STATE):
    """Builds each classifier with its parameters and checks them, before any fit.

    Raises:
        TrainingError: naming the algorithm and the parameter scikit-learn refuses
            (an unknown name such as ``rc.foo`` or a value such as ``rc.alpha=-5``).
    """
    for name in algorithms:
        settings = (params or {}).get(name, {})
        if not settings:
            continue
        try:
            estimator = ALGORITHMS[name](random_state, **dict(settings))
            validate = getattr(estimator, '_validate_params', None)
            if validate is not None:  # scikit-learn >= 1.2 checks types and ranges here
                validate()
        except (TypeError, ValueError) as exc:
            raise TrainingError('%s (%s) parameters %s: %s'
                                % (name, ALGORITHM_NAMES.get(name, name),
                                   ', '.join('%s=%r' % kv for kv in settings.items()), exc)) from None


def parse_param_settings(items):
    """Classifier parameters from ``ALGO.PARAM=VALUE`` strings (``gb.n_estimators=50``).

    Values are read as Python literals (numbers, True/False/None, quoted strings), else
    kept as text.

    Raises:
        TrainingError: on a malformed item or an unknown algorithm.
    """
    import ast
    params = {}
    for item in items or ():
        key, sep, value = str(item).partition('=')
        algo, dot, name = key.strip().partition('.')
        if not sep or not dot or not name:
            raise TrainingError('expected ALGO.PARAM=VALUE, got %r' % item)
        if algo not in ALGORITHMS:
            raise TrainingError('unknown algorithm %s in %r: choose from %s' % (algo, item, ', '.join(ALGORITHMS)))
        try:
            parsed = ast.literal_eval(value.strip())
        except (ValueError, SyntaxError):
            parsed = value.strip()
        params.setdefault(algo, {})[name] = parsed
    return params
