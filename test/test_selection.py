"""The trainer keeps the cheapest of the equally good models (sk_tracking.learning.selection)."""

import collections
import json
import os
import itertools
import math

import numpy as np
import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.learning import selection, training
from sk_tracking.learning.algorithms import TrainingError
from sk_tracking.learning.trainer_config import trainer_config


def scores(**kw):
    return collections.OrderedDict(kw)


# --- the noise margin -------------------------------------------------------------------------

def test_margin_of_a_perfect_test_score_is_one_test_row():
    # p = 1 has no binomial spread: the floor of one row is what keeps a 27-row tie honest.
    assert selection.noise_margin(1.0, None, 27) == pytest.approx(1 / 27)


def test_margin_is_the_binomial_standard_error_when_it_is_larger_than_a_row():
    assert selection.noise_margin(0.5, None, 100) == pytest.approx(math.sqrt(0.25 / 100))


def test_margin_with_folds_is_the_standard_error_of_their_mean():
    folds = [0.80, 0.90, 1.00, 0.70]
    se = np.std(folds, ddof=1) / 2.0
    assert selection.noise_margin(0.9, folds, 1000) == pytest.approx(se)


def test_margin_with_identical_folds_is_still_one_test_row():
    assert selection.noise_margin(1.0, [1.0, 1.0, 1.0], 20) == pytest.approx(1 / 20)


def test_margin_needs_a_test_row():
    with pytest.raises(ValueError, match='at least one test row'):
        selection.noise_margin(1.0, None, 0)


# --- the choice --------------------------------------------------------------------------------

def test_the_cheaper_model_one_row_behind_is_kept():
    # The issue's case: rf 1.000 against lr 0.963 on 27 rows, rf ten times the cost.
    s = scores(lr=26 / 27, rc=24 / 27, rf=1.0)
    margins = {n: selection.noise_margin(v, None, 27) for n, v in s.items()}
    chosen = selection.choose(s, margins, {'lr': 1.3, 'rc': 1.3, 'rf': 12.5})
    assert chosen.chosen == 'lr'
    assert chosen.best == 'rf'
    assert chosen.candidates == ['lr', 'rf']
    assert 'lr' in chosen.reason and 'rf' in chosen.reason and 'cheaper' in chosen.reason


def test_a_cheaper_model_outside_the_noise_is_not_kept():
    s = scores(lr=0.80, rf=1.0)
    margins = {n: selection.noise_margin(v, None, 100) for n, v in s.items()}
    chosen = selection.choose(s, margins, {'lr': 1.0, 'rf': 12.0})
    assert chosen.chosen == 'rf'
    assert chosen.candidates == ['rf']


def test_policy_best_keeps_the_best_score_whatever_it_costs():
    s = scores(lr=26 / 27, rf=1.0)
    margins = {n: selection.noise_margin(v, None, 27) for n, v in s.items()}
    chosen = selection.choose(s, margins, {'lr': 1.3, 'rf': 12.5}, policy='best')
    assert chosen.chosen == 'rf'
    assert 'policy best' in chosen.reason


def test_costs_within_the_timing_noise_count_as_equal_and_the_better_score_wins():
    s = scores(lr=0.96, rc=1.0)
    margins = {'lr': 0.05, 'rc': 0.05}
    # lr is a little cheaper, but within EQUAL_COST_RATIO: timing noise must not pick it.
    chosen = selection.choose(s, margins, {'lr': 1.0, 'rc': 1.0 * selection.EQUAL_COST_RATIO * 0.99})
    assert chosen.chosen == 'rc'


def test_equal_scores_and_costs_keep_the_first_listed():
    s = scores(gb=1.0, lr=1.0)
    chosen = selection.choose(s, {'gb': 0.1, 'lr': 0.1}, {'gb': 2.0, 'lr': 2.0})
    assert chosen.chosen == 'gb'


def test_an_unknown_policy_is_refused():
    with pytest.raises(ValueError, match='cheapest, best'):
        selection.choose(scores(lr=1.0), {'lr': 0.1}, {'lr': 1.0}, policy='fastest')


# --- the cost ----------------------------------------------------------------------------------

class CountingModel:
    """Records the rows it was asked about; each call takes one tick of a fake clock."""

    def __init__(self):
        self.calls = []

    def predict_proba(self, X):
        self.calls.append(len(X))
        return np.zeros((len(X), 2))


def test_cost_is_the_median_of_single_row_calls_after_a_warm_up():
    model = CountingModel()
    ticks = itertools.count()
    ms = selection.predict_cost_ms(model, np.zeros((3, 4)), repeats=7, clock=lambda: next(ticks) * 0.002)
    assert model.calls == [1] * 8  # one warm-up, then seven timed calls of one row each
    assert ms == pytest.approx(2.0)


def test_cost_uses_decision_function_without_probabilities():
    class Ridge:
        rows = 0

        def decision_function(self, X):
            Ridge.rows += len(X)
            return np.zeros(len(X))
    assert selection.predict_cost_ms(Ridge(), np.zeros((2, 3)), repeats=4) >= 0
    assert Ridge.rows == 5


# --- training with real scikit-learn models ----------------------------------------------------

def separable_dataset(n_per_class=30, seed=3):
    from sk_tracking.data.dataset import Dataset
    from sk_tracking.perception.layout import Layout
    layout = Layout(['pose'])
    rng = np.random.default_rng(seed)
    rows, labels = [], []
    for k, name in enumerate(['GO', 'STOP']):
        base = rng.uniform(0.2, 0.8, len(layout.column_names()))
        base[0::4] += 0.3 * k
        for _ in range(n_per_class):
            rows.append(base + rng.normal(0.0, 0.003, len(layout.column_names())))
            labels.append(name)
    return Dataset(np.array(rows), np.array(labels), layout, None, {}, '')


def test_training_keeps_the_cheaper_of_two_perfect_models_and_reports_why():
    dataset = separable_dataset()
    result = training.train(dataset, algorithms=['rf', 'lr'], params={'rf': {'n_estimators': 200}})
    assert result.results['rf'].accuracy == result.results['lr'].accuracy == 1.0
    assert result.results['rf'].predict_ms > result.results['lr'].predict_ms
    assert result.chosen == 'lr'  # rf is listed first: 'best' would keep it
    report = result.report()
    assert report['chosen'] == 'lr'
    assert report['selection']['policy'] == 'cheapest'
    assert report['selection']['candidates'] == ['rf', 'lr']
    assert list(report)[-1] == 'selection'
    assert report['algorithms']['rf']['predict_ms'] > 0
    assert result.metrics()['predict_ms'] == report['algorithms']['lr']['predict_ms']
    assert result.metrics()['selection_reason'] == report['selection']['reason']
    assert 'ms/frame' in result.table() and 'kept: ' in result.table()


def test_training_with_policy_best_keeps_the_first_of_equal_scores():
    dataset = separable_dataset()
    result = training.train(dataset, algorithms=['rf', 'lr'], params={'rf': {'n_estimators': 50}},
                            selection='best')
    assert result.chosen == 'rf'
    assert result.settings['selection'] == 'best'


def test_training_refuses_an_unknown_policy():
    with pytest.raises(TrainingError, match='selection must be one of cheapest, best'):
        training.train(separable_dataset(), algorithms=['lr'], selection='fast')


def test_the_trainer_node_refuses_an_unknown_selection(tmp_path):
    params = {'csv': 'x.csv', 'data_dir': str(tmp_path), 'selection': 'fastest'}
    with pytest.raises(ParameterError, match='parameter selection must be one of cheapest, best'):
        trainer_config(lambda name: params.get(name, MISSING))


def test_the_trainer_node_passes_its_selection_on(tmp_path):
    params = {'csv': 'x.csv', 'data_dir': str(tmp_path), 'selection': 'best'}
    assert trainer_config(lambda name: params.get(name, MISSING)).selection == 'best'
    del params['selection']
    assert trainer_config(lambda name: params.get(name, MISSING)).selection == 'cheapest'


# --- the bundle and models list say what was kept and why --------------------------------------

def test_models_list_shows_the_cost_and_why_the_model_was_kept(tmp_path, capsys):
    from sk_tracking import cli
    from sk_tracking.learning.bundle import Bundle
    from sk_tracking.learning.models_folder import models_dir
    result = training.train(separable_dataset(), algorithms=['rf', 'lr'], params={'rf': {'n_estimators': 100}})
    Bundle.from_training(result).save(os.path.join(models_dir(str(tmp_path)), 'pose'))
    assert cli.main(['models', 'list', '--data-dir', str(tmp_path)]) == 0
    line, = capsys.readouterr().out.strip().splitlines()  # still one line per bundle
    assert '%.2f ms/frame' % result.results['lr'].predict_ms in line
    assert 'kept: ' + result.selection.reason in line
    assert cli.main(['models', 'list', '--data-dir', str(tmp_path), '--json']) == 0
    entry, = json.loads(capsys.readouterr().out)
    assert entry['predict_ms'] == pytest.approx(result.results['lr'].predict_ms, abs=1e-4)
    assert entry['why'] == result.selection.reason


@pytest.mark.parametrize('field, value', [
    ('predict_ms', -1.0), ('predict_ms', 'fast'), ('predict_ms', True),
    ('selection_reason', 'two\nlines'), ('selection_reason', 'x' * 501), ('selection_reason', 7)])
def test_a_bundle_with_a_bad_cost_or_reason_is_refused_naming_the_field(field, value):
    from sk_tracking.learning.bundle import Bundle
    from sk_tracking.learning.bundle_format import BundleError, validate_meta
    result = training.train(separable_dataset(), algorithms=['lr'])
    meta = json.loads(json.dumps(Bundle.from_training(result).meta(), default=str))
    validate_meta(meta)  # the trainer's own metadata passes
    meta['metrics'][field] = value
    with pytest.raises(BundleError, match='metrics.%s' % field):
        validate_meta(meta)
