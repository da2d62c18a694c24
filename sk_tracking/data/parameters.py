"""Parameters the data and learning nodes share (the logger, the trainer, the detectors),
declared once and put in each node's Declaration."""

from typing import Any, Optional, Tuple

from sk_tracking.core.declarations import Parameter, raises_check
from sk_tracking.data.project import DEFAULT_DATA_DIR
from sk_tracking.perception.layout import LayoutError, parse_parts


def _folder_problem(value: str) -> str:
    return '' if value else 'must be a folder path'


#: The data directory: models, projects and reports go in it.
DATA_DIR_PARAMETER = Parameter('data_dir', 'text', DEFAULT_DATA_DIR, 'the data directory (~ expanded at run time)',
                               check=_folder_problem)


def optional_parts(value: Any) -> Optional[Tuple[str, ...]]:
    """The parts a parts parameter lists, None for "" (none).

    Raises:
        LayoutError: not a list of known, distinct parts (:func:`parts_problem` says it first).
    """
    return parse_parts(value) if value not in ('', None, []) else None


#: The ``check`` of a parts parameter: "" (none) or a list of known, distinct parts, so it
#: is refused in declaration order with parse_parts' own words.
parts_problem = raises_check(optional_parts, LayoutError)
