"""``dataset info PATH`` and ``dataset validate PATH``: read a recorded dataset CSV back."""

import json

from sk_tracking.data import project
from sk_tracking.data import validation


def register(subparsers):
    p = subparsers.add_parser('dataset', help='per-class counts and checks of a dataset CSV',
                              description='info: layout, rows per class and sources of a dataset CSV; '
                                          'validate: rows of the wrong width or with values that are not '
                                          'numbers, by line number (exit status 1 when any is found).')
    sub = p.add_subparsers(dest='action', metavar='ACTION')
    sub.required = True
    for name, func, text in (('info', run_info, 'layout, per-class counts, sources'),
                             ('validate', run_validate, 'check every row; non-zero exit on problems')):
        q = sub.add_parser(name, help=text)
        q.add_argument('path', help='the project CSV (its .json beside it is read when present)')
        q.add_argument('--json', action='store_true', help='print the result as JSON')
        q.set_defaults(func=func)


def run_info(args):
    from sk_tracking.commands import CommandError
    try:
        summary = validation.info(args.path)
    except project.DatasetError as exc:
        raise CommandError(str(exc)) from None
    if args.json:
        print(json.dumps(summary, indent=1))
        return 0
    print('%s: %d rows, %s' % (summary['csv'], summary['n_rows'],
                               ','.join(summary['parts']) if summary['parts']
                               else '%d values (parts unknown)' % summary['n_values']))
    width = max([len(c) for c in summary['classes']] + [5])
    for name, count in summary['classes'].items():
        print('  %-*s  %8d' % (width, name, count))
    for source in summary.get('sources') or []:
        print('  source %s: rows %d-%d' % (source['name'], source['first_row'],
                                          source['first_row'] + source['n_rows'] - 1))
    if 'mediapipe_version' in summary:
        print('  mediapipe %s, created %s, updated %s' % (summary['mediapipe_version'], summary['created'],
                                                          summary['updated']))
    return 0


def run_validate(args):
    from sk_tracking.commands import CommandError
    try:
        problems, n_rows = validation.validate(args.path)
    except project.DatasetError as exc:
        raise CommandError(str(exc)) from None
    if args.json:
        print(json.dumps({'csv': args.path, 'n_rows': n_rows, 'valid': not problems,
                          'problems': [p._asdict() for p in problems]}, indent=1))
    else:
        for p in problems:
            print('%s:%s: %s' % (args.path, p.line if p.line else 'metadata', p.message))
        print('%s: %d rows, %s' % (args.path, n_rows,
                                   'valid' if not problems else '%d problems' % len(problems)))
    return 1 if problems else 0
