"""Reading the project's YAML configuration files strictly, with errors that name the file.

PyYAML's ``safe_load`` accepts three things that make a configuration file say something
other than what its author sees, and :func:`load_yaml` refuses each of them:

- a key given twice in one mapping (``GO:`` twice): PyYAML keeps the last one silently;
- anchors and aliases (``&a`` / ``*a``, and ``<<`` merges): one line can stand for a
  structure of any size (a "billion laughs" file expands to gigabytes), and a shared
  entry is edited in one place but acts in several;
- a plain key that YAML 1.1 reads as a boolean or null (``ON``, ``OFF``, ``NO``, ``yes``,
  ``~``): a gesture class named ``NO`` would become ``False``.

It also refuses nesting deeper than :attr:`StrictLoader.MAX_DEPTH`, and reads only regular
files of at most :data:`sk_tracking.core.files.MAX_CONFIG_BYTES` (a FIFO would block the
reader for good, ``/dev/zero`` would fill the memory).

Values in messages go through :func:`brief`, so an error never formats an unbounded value.
"""

from typing import Any, Callable, Dict, List, Optional, Set

import yaml

from sk_tracking.core import files
from sk_tracking.core.errors import ConfigurationError

#: Longest rendering of a user value inside an error message, in characters.
BRIEF_CHARS = 80


def brief(value: Any, limit: int = BRIEF_CHARS) -> str:
    """``repr(value)``, cut to ``limit`` characters, for error messages.

    The repr of a container is built piece by piece and abandoned once it is long enough,
    so a huge (or self-referencing) value costs no more than a short one.
    """
    parts: List[str] = []
    _brief_into(value, parts, limit + 1, set())
    text = ''.join(parts)
    return text if len(text) <= limit else text[:limit - 3] + '...'


def cut(text: Any, limit: int = BRIEF_CHARS) -> str:
    """``text`` itself when short, else its first ``limit`` - 3 characters and "..."."""
    text = str(text)
    return text if len(text) <= limit else text[:limit - 3] + '...'


def _brief_into(value: Any, parts: List[str], budget: int, seen: Set[int]) -> None:
    """Appends pieces of value's repr to ``parts`` until ``budget`` characters are there."""
    if sum(len(p) for p in parts) >= budget:
        return
    if isinstance(value, (list, tuple, dict)):
        if id(value) in seen:
            parts.append('...')
            return
        seen = seen | {id(value)}
        opening, closing = '{}' if isinstance(value, dict) else '()' if isinstance(value, tuple) else '[]'
        parts.append(opening)
        items = value.items() if isinstance(value, dict) else ((None, v) for v in value)
        for i, (key, item) in enumerate(items):
            if sum(len(p) for p in parts) >= budget:
                return
            if i:
                parts.append(', ')
            if isinstance(value, dict):
                _brief_into(key, parts, budget, seen)
                parts.append(': ')
            _brief_into(item, parts, budget, seen)
        parts.append(closing)
    else:
        text = repr(value)
        parts.append(text[:budget])


class ConfigSyntaxError(ConfigurationError, yaml.YAMLError):
    """The file is YAML, but uses a construct this project refuses (see the module doc)."""


class StrictLoader(yaml.SafeLoader):
    """SafeLoader without anchors, aliases, merge keys, duplicate keys and bool/null keys."""

    #: Deepest nesting of mappings and sequences (PyYAML composes recursively: a file
    #: nested 100,000 deep would end in a RecursionError).
    MAX_DEPTH = 64

    def compose_node(self, parent: Optional[yaml.Node], index: Any) -> Optional[yaml.Node]:
        depth = getattr(self, '_depth', 0)
        if depth >= self.MAX_DEPTH:
            raise ConfigSyntaxError('line %d: nested more than %d deep' % (self.peek_event().start_mark.line + 1,
                                                                          self.MAX_DEPTH))
        self._depth = depth + 1
        try:
            return self._compose_node(parent, index)
        finally:
            self._depth = depth

    def _compose_node(self, parent: Optional[yaml.Node], index: Any) -> Optional[yaml.Node]:
        event = self.peek_event()
        line = event.start_mark.line + 1 if event.start_mark is not None else 0
        if isinstance(event, yaml.AliasEvent):
            raise ConfigSyntaxError('line %d: alias *%s: anchors and aliases are not allowed '
                                    '(write each value out)' % (line, event.anchor))
        if getattr(event, 'anchor', None) is not None:
            raise ConfigSyntaxError('line %d: anchor &%s: anchors and aliases are not allowed '
                                    '(write each value out)' % (line, getattr(event, 'anchor')))
        return super().compose_node(parent, index)

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> Dict[Any, Any]:
        if not isinstance(node, yaml.MappingNode):
            return super().construct_mapping(node, deep=deep)
        seen: Dict[Any, int] = {}
        for key_node, _ in node.value:
            line = key_node.start_mark.line + 1
            if key_node.tag == 'tag:yaml.org,2002:merge':
                raise ConfigSyntaxError('line %d: merge key "<<" is not allowed (write each key out)' % line)
            if isinstance(key_node, yaml.ScalarNode) and key_node.style is None and \
                    key_node.tag in ('tag:yaml.org,2002:bool', 'tag:yaml.org,2002:null'):
                kind = 'a boolean' if key_node.tag.endswith('bool') else 'null'
                raise ConfigSyntaxError('line %d: key %s reads as %s in YAML; quote it ("%s") if it is a name'
                                        % (line, key_node.value or '(empty)', kind, key_node.value))
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.get(key)
            except TypeError:  # an unhashable key: let PyYAML give its own error
                return super().construct_mapping(node, deep=deep)
            if first is not None:
                raise ConfigSyntaxError('line %d: key %s appears twice in one mapping (first on line %d)'
                                        % (line, brief(key), first))
            seen[key] = line
        return super().construct_mapping(node, deep=deep)


def loads(text: str) -> Any:
    """Parses YAML text with :class:`StrictLoader`.

    Raises:
        yaml.YAMLError: not valid YAML, or a refused construct (ConfigSyntaxError).
    """
    return yaml.load(text, Loader=StrictLoader)  # noqa: S506 - StrictLoader is a SafeLoader


def load_yaml(path: str, error_cls: Callable[[str], Exception], what: str = '') -> Any:
    """The parsed content of a YAML file, read strictly (see the module docstring).

    Args:
        path: the file.
        error_cls: the caller's exception type (an ActionMapError, DroneConfigError, ...).
        what: what the file is, for the message ("the action mapping").

    Raises:
        error_cls: the file cannot be read (missing, a FIFO or a device, larger than
            :data:`sk_tracking.core.files.MAX_CONFIG_BYTES`), is not valid YAML, or uses a
            construct that is refused; the message names the file (and the line).
    """
    try:
        text = files.read_text(path, files.MAX_CONFIG_BYTES)
        return yaml.load(text, Loader=StrictLoader)  # noqa: S506 - a SafeLoader
    except OSError as exc:
        raise error_cls('%s: cannot read%s: %s' % (path, ' ' + what if what else '', exc.strerror)) from None
    except UnicodeDecodeError as exc:
        raise error_cls('%s: not UTF-8 text: %s' % (path, exc.reason)) from None
    except ConfigSyntaxError as exc:
        raise error_cls('%s: %s' % (path, exc)) from None
    except yaml.YAMLError as exc:
        raise error_cls('%s: not valid YAML: %s' % (path, exc)) from None
