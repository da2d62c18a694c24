"""``dataset validate`` and ``dataset info``: a dataset's problems by line number, and its summary."""

import os

from sk_tracking.data.dataset import PARTIAL_LINE, Problem, metadata_problems, scan
from sk_tracking.data.project import DatasetError


def validate(csv_path, max_problems=100):
    """Checks a dataset CSV row by row, and its metadata when present.

    Findings: a bad header; rows of the wrong width; empty classes or classes with
    control characters; values that are not finite numbers or out of range (the first
    per row, with its column name); bytes that are not UTF-8; a torn last line;
    metadata that disagrees with the file (:func:`metadata_problems`, which
    ``read_dataset`` refuses on too). The header is line 1.

    Args:
        csv_path: the CSV file.
        max_problems: stop listing after this many (the rest are counted).

    Returns:
        (problems, n_rows): a list of :class:`Problem` (empty: valid) and the number of
        data rows read.

    Raises:
        DatasetError: if the file cannot be opened.
    """
    found = scan(csv_path)
    problems = list(found.problems)
    if found.torn is not None:
        problems.append(Problem(found.torn[0], PARTIAL_LINE))
    problems.extend(metadata_problems(found))  # read_dataset refuses on the same findings
    problems.sort(key=lambda p: p.line)
    if len(problems) > max_problems:
        extra = len(problems) - max_problems
        problems = problems[:max_problems] + [Problem(0, '%d more problems not listed' % extra)]
    return problems, found.n_rows


def info(csv_path):
    """A summary of a dataset CSV: layout, row count, per-class counts, sources.

    Returns:
        dict with ``csv``, ``parts`` (None when the header fits no single layout),
        ``n_values``, ``n_rows``, ``classes`` (counted from the rows) and, from the
        metadata when present, ``sources``, ``mediapipe_version``, ``created``, ``updated``.

    Raises:
        DatasetError: if the file cannot be read or is not a dataset CSV.
    """
    found = scan(csv_path, values=False)
    if not found.header or found.header[0] != 'class':
        raise DatasetError('%s is not a dataset CSV: %s' % (csv_path, found.header_error))
    meta_problems = [p for p in found.problems if p.line == 0]
    if meta_problems:
        raise DatasetError(meta_problems[0].message)
    out = {'csv': os.path.abspath(csv_path),
           'parts': list(found.layout.parts) if found.layout else None,
           'n_values': len(found.header) - 1,
           'n_rows': found.n_rows,
           'classes': dict(sorted(found.classes.items()))}
    if found.metadata is not None:
        for key in ('sources', 'mediapipe_version', 'created', 'updated'):
            out[key] = found.metadata.get(key)
    return out
