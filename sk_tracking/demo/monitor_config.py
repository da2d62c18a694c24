"""The demo monitor's parameters: when a run is over, where its summary goes, what it says.

Declared once (:data:`MONITOR_PARAMETERS`) and read by :func:`monitor_config`; the
planned path the monitor sets beside the driven one has parameters of its own
(:data:`sk_tracking.control.planned_path.PLAN_PARAMETERS`). No ROS.
"""

import collections
import os
from typing import Any, List, Optional

from sk_tracking.core import files
from sk_tracking.core.declarations import Declaration, Lookup, Parameter
from sk_tracking.core.params import ParameterError
from sk_tracking.demo.report import model_figures

MonitorConfig = collections.namedtuple('MonitorConfig', [
    'out_dir', 'idle_end_s', 'max_duration_s', 'max_frames_saved', 'ignore_before_s', 'intro_lines', 'model'])


def _lines_problem(value: Any) -> str:
    return '' if isinstance(value, (list, tuple)) else 'must be a list of lines, got %r' % (value,)


#: The monitor's own parameters.
MONITOR_PARAMETERS = Declaration('demo_monitor', [
    Parameter('out_dir', 'text', 'demo_results',
              'summary.txt/.json, path.png and frames/ go here (relative: in ROS_HOME, ~/.ros)'),
    Parameter('idle_end_s', 'number', 2.5, 'no landmarks for this long (wall clock): the run is over',
              minimum=0.1, unit='s'),
    Parameter('max_duration_s', 'number', 300.0, 'the longest run (wall clock; .inf: until landmarks stop)',
              minimum=1.0, allow_inf=True, unit='s'),
    Parameter('max_frames_saved', 'integer', 8, 'annotated frames saved, one per action that holds', minimum=0),
    Parameter('ignore_before_s', 'number', 0.0,
              "messages stamped earlier are not counted (the video-time publisher's probes)", minimum=0.0, unit='s'),
    Parameter('intro_lines', 'value', [], 'lines put first in the summary', check=_lines_problem),
    Parameter('train_report', 'text', '', "train --report-json's file: the model's figures in the summary"),
    Parameter('held_back', 'text', '', "evaluate --json's file on frames held back from training"),
    Parameter('end_launch', 'flag', False, 'end the roslaunch (as Ctrl-C would) when the run is over'),
], 'watches a run of the main job and writes what happened when it is over')


def out_dir_of(value: str, ros_home: str) -> str:
    """``out_dir`` as an absolute path: a relative one is taken in ``ros_home``, not the cwd."""
    folder = os.path.expanduser(value)
    return os.path.abspath(folder if os.path.isabs(folder) else os.path.join(ros_home, folder))


def read_json(name: str, path: str) -> Optional[Any]:
    """The JSON document at ``path`` (parameter ``name``), or None when ``path`` is "".

    Raises:
        ParameterError: naming ``name``: the file cannot be read or is not JSON.
    """
    if not path:
        return None
    try:  # a regular file only (a FIFO would block the monitor), bounded in size and nesting
        return files.loads_json(files.read_bytes(os.path.expanduser(path), files.MAX_METADATA_BYTES))
    except OSError as exc:
        raise ParameterError('parameter %s: %s cannot be read as JSON: %s' % (name, path, exc.strerror or exc)) from None
    except ValueError as exc:
        raise ParameterError('parameter %s: %s cannot be read as JSON: %s' % (name, path, exc)) from None


def monitor_config(lookup: Lookup, ros_home: str) -> MonitorConfig:
    """The monitor's parameters (:data:`MONITOR_PARAMETERS`), read and checked once.

    Args:
        lookup: callable name -> value or MISSING (the node's private parameters).
        ros_home: where a relative ``out_dir`` goes (rospkg.get_ros_home()).

    Raises:
        ParameterError: naming the first bad parameter (``train_report``/``held_back``
            together when their documents are not a train report and an evaluate JSON).
    """
    v = MONITOR_PARAMETERS.read(lookup)
    try:
        model = model_figures(read_json('train_report', v.train_report), read_json('held_back', v.held_back))
    except (KeyError, TypeError, ValueError) as exc:
        if isinstance(exc, ParameterError):
            raise
        raise ParameterError('parameters train_report/held_back: not a train report and an evaluate '
                             'JSON: %r missing or wrong' % (exc,)) from None
    lines: List[str] = [str(line) for line in v.intro_lines]
    return MonitorConfig(out_dir=out_dir_of(v.out_dir, ros_home), idle_end_s=v.idle_end_s,
                         max_duration_s=v.max_duration_s, max_frames_saved=v.max_frames_saved,
                         ignore_before_s=v.ignore_before_s, intro_lines=lines, model=model)
