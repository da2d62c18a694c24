"""Command-line entry point: ``python -m sk_tracking <subcommand> ...``.

Each subcommand lives in its own module under ``sk_tracking.commands`` and exposes
``register(subparsers)``, which adds its parser and sets ``func``; ``func(args)``
returns the exit status. Errors the user can fix are raised as :class:`sk_tracking.commands.CommandError`
(a ConfigurationError) and printed without a traceback, as is any other ConfigurationError that reaches
here (a ``source`` value with an unknown prefix: ``SourceParameterError``).
"""

import argparse
import importlib
import sys

from sk_tracking.commands import USER_ERRORS, check_common

#: Subcommand modules, in the order ``--help`` lists them.
COMMAND_MODULES = (
    'sk_tracking.commands.landmarks',
    'sk_tracking.commands.gestures',
    'sk_tracking.commands.record',
    'sk_tracking.commands.dataset',
    'sk_tracking.commands.train', 'sk_tracking.commands.predict', 'sk_tracking.commands.models',
    'sk_tracking.commands.evaluate',
    'sk_tracking.commands.augment', 'sk_tracking.commands.train_motion',
)


def build_parser():
    parser = argparse.ArgumentParser(prog='python -m sk_tracking',
                                     description='Offline tools of sk_tracking.')
    subparsers = parser.add_subparsers(dest='command', metavar='COMMAND')
    subparsers.required = True
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        check_common(args)
        return args.func(args) or 0
    except USER_ERRORS as exc:
        print('sk_tracking %s: %s' % (args.command, exc), file=sys.stderr)
        return getattr(exc, 'status', 2)
    except BrokenPipeError:  # e.g. piped into head
        return 0
