"""What a class name may be: the one check of class names, whichever way they come in.

``record`` (``--classes``, labels files, bag messages), the logger, the publisher's
schedule, ``train``, ``dataset validate`` and every reader ask :func:`class_name_problem`,
so a name one of them refuses is refused by all.

This module is plain Python; it never imports rospy or mediapipe."""

from typing import Optional


#: Longest class name, in characters: a class is a label on a screen, a key of an action
#: map and a CSV field; 5,000 characters is a broken or hostile input, not a gesture.
MAX_CLASS_NAME_CHARS = 64

#: First characters a spreadsheet takes for a formula (CSV injection: ``=cmd|calc``).
FORMULA_PREFIXES = ('=', '+', '-', '@')

#: What a class name may be, for messages.
CLASS_NAME_RULE = ('a class name is 1 to %d characters, without commas, quotes, control characters, '
                   'spaces at either end or a first %s' % (MAX_CLASS_NAME_CHARS, ' '.join(FORMULA_PREFIXES)))


def class_name_problem(name: object) -> Optional[str]:
    """Why ``name`` cannot be a class, or None when it can.

    The one check of class names: ``record`` (``--classes``, labels files, bag messages),
    the logger, the publisher's schedule, ``train``, ``dataset validate`` and every reader
    ask it, so a name one of them refuses is refused by all. A class is one plain CSV
    field that reads back as itself: not empty; no control character (a NUL or a line
    break is cut or split by CSV readers, which merges classes); no comma or double
    quote (the field would need quoting, and ``--classes`` lists split on commas); no
    space at either end (``"GO "`` and ``"GO"`` would be two classes that look like one);
    at most :data:`MAX_CLASS_NAME_CHARS` characters; not starting with one of
    :data:`FORMULA_PREFIXES` (a spreadsheet opening the CSV would run it as a formula).
    """
    if not isinstance(name, str):
        return 'class %r is not text' % (name,)
    if not name:
        return 'empty class'
    shown = name if len(name) <= 40 else name[:40] + '...'
    bad = [ch for ch in name if ord(ch) < 32 or ord(ch) == 127]
    if bad:
        return 'class %r has a control character (%r)' % (shown, bad[0])
    if len(name) > MAX_CLASS_NAME_CHARS:
        return 'class %r is %d characters long; a class name has at most %d' % (shown, len(name), MAX_CLASS_NAME_CHARS)
    if ',' in name or '"' in name:
        return 'class %r has a comma or a quote (a class name is one plain CSV field)' % (shown,)
    if name != name.strip():
        return 'class %r has a space at its start or end (it would be another class than %r)' % (shown, name.strip())
    if name.startswith(FORMULA_PREFIXES):
        return 'class %r starts with %r, which spreadsheets run as a formula' % (shown, name[0])
    return None
