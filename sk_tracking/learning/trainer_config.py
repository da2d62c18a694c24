"""The trainer node's parameters, declared once (:data:`TRAINER_PARAMETERS`), and its
configuration: every output path checked before any training."""

import collections
import os
from typing import Any, Callable

from sk_tracking.core.config_files import brief
from sk_tracking.core.declarations import REQUIRED, Declaration, Parameter, raises_check
from sk_tracking.core.params import ParameterError
from sk_tracking.core.paths import PathError, check_data_dir
from sk_tracking.data.parameters import DATA_DIR_PARAMETER, optional_parts, parts_problem
from sk_tracking.data.project import expand_data_dir
from sk_tracking.learning.algorithms import (DEFAULT_ALGORITHMS, DEFAULT_RANDOM_STATE, DEFAULT_TEST_SIZE,
                                             FEATURE_KINDS, MAX_RANDOM_STATE, TrainingError, parse_algorithms)
from sk_tracking.learning.selection import POLICIES
from sk_tracking.learning.splits import SPLIT_MODES
from sk_tracking.learning.trainer import output_paths

#: What ``confusion_png`` says for "no PNG".
NO_PNG = 'none'


_parsed_algorithms_problem = raises_check(parse_algorithms, TrainingError)


def _algorithms_problem(value: Any) -> str:
    if not isinstance(value, (str, list, tuple)):
        return 'must be a comma list of algorithm names, got %s' % brief(value)
    return _parsed_algorithms_problem(value)


TRAINER_PARAMETERS = Declaration('trainer.py', [
    Parameter('csv', 'text', REQUIRED, 'the dataset CSV to train on (relative: in data_dir)'),
    DATA_DIR_PARAMETER,
    Parameter('out', 'text', '', 'the bundle path ("": <data_dir>/models/<csv name>.skbundle)'),
    Parameter('parts', 'value', '', 'comma list of a bare CSV\'s parts ("": the metadata\'s or the width\'s)',
              check=parts_problem),
    Parameter('report_json', 'text', '', 'the JSON report ("": none)'),
    Parameter('confusion_png', 'text', '', 'the confusion-matrix PNG ("": beside the bundle, "none": no PNG)'),
    Parameter('allow_outside_data_dir', 'flag', False, 'out, report_json and confusion_png may resolve outside data_dir'),
    Parameter('algorithms', 'value', ','.join(DEFAULT_ALGORITHMS), 'the pipelines to train and compare (comma list)',
              check=_algorithms_problem),
    Parameter('features', 'text', 'normalised', 'the landmark features', choices=tuple(FEATURE_KINDS)),
    Parameter('test_size', 'number', DEFAULT_TEST_SIZE, 'the share of rows held out for the test',
              minimum=0.01, maximum=0.99),
    Parameter('random_state', 'integer', DEFAULT_RANDOM_STATE, 'the seed of the split and the models (32 bits)',
              minimum=0, maximum=MAX_RANDOM_STATE),
    Parameter('split', 'text', 'auto', 'how rows are split for the test', choices=tuple(SPLIT_MODES)),
    Parameter('cv_folds', 'integer', 0, 'cross-validation folds (0: none)', minimum=0,
              check=lambda folds: 'must be 0 (none) or >= 2, got 1' if folds == 1 else ''),
    Parameter('selection', 'text', 'cheapest',
              'cheapest: the cheapest per frame within one standard error of the best; best: the best score',
              choices=tuple(POLICIES)),
    Parameter('drop_empty', 'flag', False, 'rows holding nobody are left out and counted (false: refused)'),
    Parameter('replace', 'flag', False, 'out may replace any bundle (false: only one trained on this dataset)'),
    Parameter('end_launch', 'flag', False, 'the end of training ends the launch, as Ctrl-C would (train.launch)'),
], 'trains the pipelines on a dataset CSV, saves the chosen bundle, its report and confusion matrix, exits')

TrainerConfig = collections.namedtuple('TrainerConfig', [
    'csv', 'data_dir', 'out', 'parts', 'report_json', 'algorithms', 'features', 'test_size',
    'random_state', 'split', 'cv_folds', 'confusion_png', 'allow_outside_data_dir', 'drop_empty', 'replace',
    'selection'])


def trainer_config(lookup: Callable) -> TrainerConfig:
    """The trainer node's parameters (:data:`TRAINER_PARAMETERS`), validated, with the
    output paths resolved.

    ``csv`` is taken in ``data_dir`` when relative. No output may resolve outside
    ``data_dir`` (unless ``allow_outside_data_dir``) or be the dataset, its metadata,
    another project's file or (``report_json``, ``confusion_png``) a bundle
    (:func:`sk_tracking.learning.trainer.output_paths`): each is checked here, so a bad one
    is a bad parameter (exit 2) before any training, never a failure after the bundle is
    saved.

    Args:
        lookup: callable name -> value or :data:`sk_tracking.core.params.MISSING`.

    Raises:
        sk_tracking.core.params.ParameterError: naming the first bad parameter.
    """
    v = TRAINER_PARAMETERS.read(lookup)
    data_dir = expand_data_dir(v.data_dir)
    try:
        check_data_dir(data_dir)
    except PathError as exc:
        raise ParameterError('parameter data_dir: %s' % exc) from None
    csv_path = os.path.join(data_dir, os.path.expanduser(v.csv))
    out, report = v.out or None, v.report_json or None
    png = '' if v.confusion_png.lower() == NO_PNG else (v.confusion_png or None)
    for name, given in (('out', {}), ('report_json', {'report_json': report}),
                        ('confusion_png', {'confusion_png': png})):
        try:
            output_paths(csv_path, data_dir, allow_outside=v.allow_outside_data_dir, replace=v.replace,
                         replace_hint='replace:=true', **dict({'out': out, 'confusion_png': ''}, **given))
        except PathError as exc:
            raise ParameterError('parameter %s: %s' % (name, exc)) from None
    try:
        bundle_path, png_path, report_path = output_paths(csv_path, data_dir, out, report, png,
                                                          v.allow_outside_data_dir, v.replace,
                                                          replace_hint='replace:=true')
    except PathError as exc:
        raise ParameterError('parameters out, report_json, confusion_png: %s' % exc) from None
    return TrainerConfig(
        csv=csv_path, data_dir=data_dir, out=bundle_path, parts=optional_parts(v.parts), report_json=report_path,
        algorithms=parse_algorithms(v.algorithms), features=v.features, test_size=v.test_size, random_state=v.random_state,
        split=v.split, cv_folds=v.cv_folds, confusion_png=png_path, allow_outside_data_dir=v.allow_outside_data_dir,
        drop_empty=v.drop_empty, replace=v.replace, selection=v.selection)
