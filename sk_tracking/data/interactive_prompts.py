"""The original project's terminal prompts (project name, number of positions, their names).

Kept for people who like them (``record --interactive``); nothing calls them by default,
and never under a launch file.

This module never imports rospy.
"""

from typing import Any, Callable, List, Tuple

from sk_tracking.core.params import ParameterError
from sk_tracking.data.recording_schedule import parse_classes


def parse_count(value: Any, name: str, minimum: int = 1) -> int:
    """Reads a whole number >= ``minimum`` typed at a prompt, naming ``name`` when it is not one."""
    if isinstance(value, bool) or isinstance(value, float) and not value.is_integer():
        raise ParameterError('parameter %s must be a whole number, got %r' % (name, value))
    try:
        number = int(str(value).strip()) if isinstance(value, str) else int(value)
    except (TypeError, ValueError):
        raise ParameterError('parameter %s must be a whole number, got %r' % (name, value)) from None
    if number < minimum:
        raise ParameterError('parameter %s must be >= %d, got %d' % (name, minimum, number))
    return number


def ask_interactively(ask: Callable[[str], str] = input,
                      say: Callable[[str], Any] = print) -> Tuple[str, Tuple[str, ...]]:
    """The original project's prompts: project name, how many positions, each name.

    Only for a person at a terminal (``record --interactive``); never under a launch file.

    Args:
        ask: prompt function returning the typed answer.
        say: output function for retries.

    Returns:
        (project, classes).
    """
    project = ''
    while not project:
        project = ask('What is your project name ? ').strip()
    while True:
        answer = ask('How many positions do you want to set up ? ').strip()
        try:
            count = parse_count(answer, 'positions')
            break
        except ParameterError:
            say('Please write a whole number of at least 1')
    classes: List[str] = []
    while len(classes) < count:
        name = ask('Name of position %d ? ' % (len(classes) + 1)).strip()
        try:
            parse_classes(classes + [name])
        except ParameterError as exc:
            say(str(exc).replace('parameter classes', 'position names'))
            continue
        classes.append(name)
    return project, tuple(classes)
