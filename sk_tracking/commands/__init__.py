"""Subcommands of ``python -m sk_tracking`` (see sk_tracking.cli), one module each."""


class CommandError(Exception):
    """A user-facing error: printed as ``sk_tracking <cmd>: message``, no traceback.

    Args:
        message: the one line to print.
        status: the exit status: 2 (the default) for a usage error the user can fix in
            the command line or the input files, 1 for a failure to write.
    """

    def __init__(self, message, status=2):
        super().__init__(message)
        self.status = status
