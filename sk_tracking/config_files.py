"""Reading the project's YAML configuration files with errors that name the file."""

import yaml


def load_yaml(path, error_cls, what=''):
    """The parsed content of a YAML file.

    Args:
        path: the file.
        error_cls: the caller's exception type (an ActionMapError, DroneConfigError, ...).
        what: what the file is, for the message ("the action mapping").

    Raises:
        error_cls: the file cannot be read, or is not valid YAML; the message names it.
    """
    try:
        with open(path, encoding='utf-8') as stream:
            return yaml.safe_load(stream)
    except OSError as exc:
        raise error_cls('%s: cannot read%s: %s' % (path, ' ' + what if what else '', exc.strerror)) from None
    except yaml.YAMLError as exc:
        raise error_cls('%s: not valid YAML: %s' % (path, exc)) from None
