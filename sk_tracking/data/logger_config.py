"""The CSV logger node's parameters, declared once (:data:`LOGGER_PARAMETERS`), and its
configuration: the project files checked for writing before it subscribes."""

import collections
from typing import Callable

from sk_tracking.core import paths
from sk_tracking.core.declarations import Declaration, Parameter, raises_check
from sk_tracking.core.params import ParameterError
from sk_tracking.data.parameters import DATA_DIR_PARAMETER, optional_parts, parts_problem
from sk_tracking.data.project import DatasetError, check_project_name, expand_data_dir, project_paths

#: Longest flush period the logger accepts, in seconds: a process killed with SIGKILL
#: loses at most the rows of one period, and the README promises at most a second.
MAX_FLUSH_PERIOD_S = 1.0


_project_problem = raises_check(check_project_name, DatasetError)


LOGGER_PARAMETERS = Declaration('listener.py', [
    DATA_DIR_PARAMETER,
    Parameter('project', 'value', 'demo', 'the project: <data_dir>/<project>.csv and .json', check=_project_problem),
    Parameter('required_parts', 'value', '', 'comma list of parts a frame must hold to be written ("": none)',
              check=parts_problem),
    Parameter('flush_period_s', 'number', 1.0, 'rows are written at least this often (what a SIGKILL can lose)',
              minimum=0.001, maximum=MAX_FLUSH_PERIOD_S, unit='s'),
    Parameter('source_name', 'value', '', 'the source named in the metadata ("": the input topic)'),
    Parameter('allow_outside_data_dir', 'flag', False,
              'project files may resolve, through a symlink, outside data_dir'),
    Parameter('end_launch_after', 'text', '', 'the node whose exit ends the launch, after every row is written '
              '(record.launch; "": none)'),
], 'appends every labelled H_Topic frame to a project CSV and its metadata')

LoggerConfig = collections.namedtuple('LoggerConfig', [
    'data_dir', 'project', 'required_parts', 'flush_period_s', 'source_name', 'csv_path', 'json_path',
    'allow_outside_data_dir', 'end_launch_after'])


def logger_config(lookup: Callable) -> LoggerConfig:
    """The CSV logger node's configuration from its parameters (:data:`LOGGER_PARAMETERS`).

    ``data_dir`` is expanded here, at run time. The project files are checked for writing
    here (see :func:`sk_tracking.data.project.project_paths`), so the node refuses a bad
    one before it subscribes.

    Args:
        lookup: callable name -> value or :data:`sk_tracking.core.params.MISSING`.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    v = LOGGER_PARAMETERS.read(lookup)
    try:
        paths.check_data_dir(expand_data_dir(v.data_dir))
    except paths.PathError as exc:
        raise ParameterError('parameter data_dir: %s' % exc) from None
    project = check_project_name(v.project)  # a number from YAML (2024) is a name too
    try:
        csv_path, json_path = project_paths(v.data_dir, project, v.allow_outside_data_dir)
    except DatasetError as exc:
        raise ParameterError('parameter project: %s' % exc) from None
    return LoggerConfig(
        data_dir=expand_data_dir(v.data_dir), project=project, required_parts=optional_parts(v.required_parts) or (),
        flush_period_s=v.flush_period_s, source_name=str(v.source_name), csv_path=csv_path, json_path=json_path,
        allow_outside_data_dir=v.allow_outside_data_dir, end_launch_after=v.end_launch_after)
