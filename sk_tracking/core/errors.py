"""The one base class of configuration errors.

A node's configuration is built from its parameters and the files they name; every
library error raised for a value that cannot be used there (a parameter, a rule setting,
a robot or action YAML) derives from :class:`ConfigurationError`, so the node start-up
(``sk_tracking.ros.params.build_or_exit``) catches them all the same way: one line
naming the node and the parameter, exit code 2. Errors of the data (a dataset, a model
bundle), of writes and of live messages are not configuration errors.
"""


class ConfigurationError(ValueError):
    """A parameter or configuration value that cannot be used. The message names it."""
