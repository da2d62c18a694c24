"""Subcommands of ``python -m sk_tracking`` (see sk_tracking.cli), one module each."""

from sk_tracking.core.errors import ConfigurationError


class CommandError(ConfigurationError):
    """A user-facing error: printed as ``sk_tracking <cmd>: message``, no traceback.

    A ConfigurationError (what the user gave the command cannot be used), so the command
    line prints it as it prints the library's (:data:`USER_ERRORS`).

    Args:
        message: the one line to print.
        status: the exit status: 2 (the default) for a usage error the user can fix in
            the command line or the input files, 1 for a failure to write.
    """

    def __init__(self, message, status=2):
        super().__init__(message)
        self.status = status


#: What the command line prints as one line, without a traceback: a CommandError, and any
#: other ConfigurationError a library raises for what the user gave (a ``source`` value
#: with an unknown prefix: ``SourceParameterError``), with exit status 2.
USER_ERRORS = (ConfigurationError,)


def check_common(args):
    """Checks the options several subcommands share, the same way for each.

    ``--max-frames`` (``record``, ``landmarks``, ``gestures``, ``predict``, any command
    with it) must be a whole number >= 1: ``-1`` or ``0`` would read nothing and end with
    exit 0, as if a recording or a run had succeeded.

    Raises:
        CommandError: one line naming the option (exit 2).
    """
    max_frames = getattr(args, 'max_frames', None)
    if max_frames is not None and (isinstance(max_frames, bool) or max_frames < 1):
        raise CommandError('--max-frames must be >= 1 (frames or messages to read), got %s' % (max_frames,))
