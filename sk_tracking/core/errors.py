"""The four families of the package's errors: configuration, data, model and runtime.

Every exception class of the package derives from exactly one of them
(``test/test_errors.py`` walks every module to check it, and that no class name is used
twice), so a caller can tell what went wrong by the family alone:

- :class:`ConfigurationError`: a node's configuration is built from its parameters and
  the files they name; every library error raised for a value that cannot be used there
  (a parameter, a rule setting, a robot or action YAML, a command's arguments) derives
  from it, so the node start-up (``sk_tracking.ros.params.build_or_exit``) catches them
  all the same way: one line naming the node and the parameter, exit code 2.
- :class:`DataError`: what the package reads or writes cannot be used: a dataset, a
  recording's labels, a bag, a landmark layout, an input file, a path in the data
  directory, a message (an image, a joint trajectory) that came in.
- :class:`ModelError`: a trained model that cannot be made or used: a bundle that does
  not load or verify, whose layout the data does not carry, a training that fails.
- :class:`RuntimeFailure`: something that was working fails while running: a frame
  source, a detector worker, a benchmark's media.

The family bases keep the built-in bases callers catch (``ValueError`` for the first
three, ``RuntimeError`` for the last); a class that callers also catch as ``OSError``
lists ``OSError`` first (``class NotRegularFileError(OSError, DataError)``), so
``errno`` and ``strerror`` keep working.
"""


class ConfigurationError(ValueError):
    """A parameter or configuration value that cannot be used. The message names it."""


class DataError(ValueError):
    """Data read or written by the package (a file, a message, a path) that cannot be used; the message says why."""


class ModelError(ValueError):
    """A model (a bundle, a classifier, a training) that cannot be made or used; the message says why."""


class RuntimeFailure(RuntimeError):
    """A part that fails while running (a source, a worker, a device); the message says which and why."""
