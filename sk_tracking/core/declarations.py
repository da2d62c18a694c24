"""Each node's parameters, declared once, as data.

A node's parameters are a :class:`Declaration`: a list of :class:`Parameter` entries, each
with its name, kind, default, bounds or choices, unit, whether it can be tuned live and one
line of documentation. Everything else comes from that one list:

- the validation with its one-line errors (:meth:`Declaration.read`, through
  :class:`sk_tracking.core.params.Params`, so the messages are the same everywhere);
- the dynamic_reconfigure description (:meth:`Declaration.tunables`);
- the parameter tables of ``docs/parameters.md`` (:meth:`Declaration.markdown`,
  written by ``tools/parameter_docs.py``);
- the check that a launch file passes only parameters the node declares
  (``test/test_declarations.py``).

A config builder reads its node's values with ``DECLARATION.read(lookup)`` and then only
builds what needs several values at once (a camera model, a source): it never writes a
type, a bound or a default of its own. The registry of every node's declaration is
:mod:`sk_tracking.nodes`.
"""

import math
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterable, Iterator, List, Mapping, Optional, Tuple, Type

from sk_tracking.core.params import MISSING, ParameterError, Params
from sk_tracking.core.tuning import Tunable

#: Each kind and the value it reads as.
KINDS = {
    'number': 'a finite float within the bounds (infinity too with allow_inf)',
    'integer': 'a whole number within the bounds',
    'flag': '"enable"/"disable" or a boolean',
    'text': 'a string, stripped (one of choices when given)',
    'topic': 'a legal ROS topic name ("" too when optional)',
    'topics': 'a list of topic names, YAML or comma-separated ("" too when optional)',
    'frame_id': 'a legal TF frame id',
    'value': 'any value a parameter can hold; the config builder parses it (a crop, a dict, a source)',
}
#: The kinds dynamic_reconfigure can tune, and its names for them.
TUNABLE_KINDS = {'number': 'double', 'integer': 'int'}

Lookup = Callable[[str], Any]


@dataclass(frozen=True)
class Parameter:
    """One parameter of a node.

    Attributes:
        name: the parameter's name (``~name``).
        kind: one of :data:`KINDS`.
        default: the value when the parameter is not set (:data:`REQUIRED`: it must be).
        doc: one line for the docs' table (and rqt_reconfigure).
        minimum: the smallest value (``number``, ``integer``), or None.
        maximum: the largest value, or None.
        above: the value must be strictly greater than ``minimum``.
        below: the value must be strictly less than ``maximum``.
        choices: the values a ``text`` may take, or None.
        unit: the unit of a number ("s", "Hz", "m/s"), or "".
        tunable: dynamic_reconfigure may change it while the node runs.
        optional: a ``topic``/``topics``/``frame_id`` may be "" (none).
        allow_inf: a ``number`` may be infinite (the doc says what that means).
        original: the original project's global ``/name`` is read when ``~name`` is not set.
        check: a rule on the value read beyond type and bounds: callable value -> '' or
            the problem (the message becomes ``parameter NAME <problem>``, or
            ``parameter NAME: <why>`` for a problem ``': <why>'``).
    """

    name: str
    kind: str
    default: Any
    doc: str
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    above: bool = False
    below: bool = False
    choices: Optional[Tuple[str, ...]] = None
    unit: str = ''
    tunable: bool = False
    optional: bool = False
    allow_inf: bool = False
    original: bool = False
    check: Optional[Callable[[Any], str]] = None

    def __post_init__(self) -> None:
        problem = self._problem()
        if problem:
            raise ValueError('declaration of %s: %s' % (self.name, problem))

    def _problem(self) -> str:
        if self.kind not in KINDS:
            return 'kind must be one of %s, got %r' % (', '.join(KINDS), self.kind)
        if not self.doc or '\n' in self.doc:
            return 'doc must be one line'
        if (self.minimum is not None or self.maximum is not None) and self.kind not in ('number', 'integer'):
            return 'only numbers have bounds'
        if self.choices is not None and self.kind != 'text':
            return 'only text has choices'
        if self.tunable and self.kind not in TUNABLE_KINDS:
            return 'only numbers can be tuned live'
        if self.above and self.minimum is None:
            return 'above needs a minimum'
        if self.below and self.maximum is None:
            return 'below needs a maximum'
        if self.default is not REQUIRED and self.kind in ('number', 'integer', 'text', 'flag', 'frame_id',
                                                          'topic', 'topics'):
            try:
                self.read(lambda _: MISSING)
            except ParameterError as exc:
                return 'the default does not pass its own checks: %s' % exc
        return ''

    def read(self, lookup: Lookup) -> Any:
        """The value of this parameter through ``lookup``, checked.

        Raises:
            ParameterError: naming the parameter.
        """
        params = Params(lookup)
        if self.default is REQUIRED:
            value = lookup(self.name)
            if value is MISSING or (isinstance(value, str) and not value.strip()):
                raise ParameterError('parameter %s is required: %s' % (self.name, self.doc))
            default = value
        else:
            default = self.default
        kind = self.kind
        if kind == 'number':
            value = params.number(self.name, default, self.minimum, self.maximum, self.allow_inf)
            if self.above and self.minimum is not None and value <= self.minimum:
                raise ParameterError('parameter %s must be > %g, got %g' % (self.name, self.minimum, value))
            if self.below and self.maximum is not None and value >= self.maximum:
                raise ParameterError('parameter %s must be < %g, got %g' % (self.name, self.maximum, value))
        elif kind == 'integer':
            value = params.integer(self.name, default, self.minimum, self.maximum)
            if self.above and self.minimum is not None and value <= self.minimum:
                raise ParameterError('parameter %s must be > %d, got %d' % (self.name, self.minimum, value))
        elif kind == 'flag':
            value = params.flag(self.name, default)
        elif kind == 'text':
            value = params.text(self.name, default, self.choices)
        elif kind == 'topic':
            value = params.topic(self.name, default, self.optional)
        elif kind == 'topics':
            value = params.topics(self.name, default, self.optional)
        elif kind == 'frame_id':
            value = params.raw(self.name, default)
            if not (self.optional and isinstance(value, str) and not value.strip()):
                value = params.frame_id(self.name, default)
            else:
                value = ''
        else:
            value = params.raw(self.name, default)
        if self.check is not None:
            problem = self.check(value)
            if problem:
                # "must be ..." reads after the name; ": why" (another library's message) after a colon.
                raise ParameterError('parameter %s%s%s' % (self.name, '' if problem.startswith(':') else ' ', problem))
        return value

    def bounds_text(self) -> str:
        """The bounds or choices as the docs show them ("" for none)."""
        if self.choices is not None:
            return ', '.join('`%s`' % c for c in self.choices)
        number = '%d' if self.kind == 'integer' else '%g'  # a 32-bit seed in full, not 4.29497e+09
        low = '' if self.minimum is None else ('> ' if self.above else '≥ ') + number % self.minimum
        high = '' if self.maximum is None else ('< ' if self.below else '≤ ') + number % self.maximum
        return ', '.join(p for p in (low, high) if p)


def raises_check(parse: Callable[[Any], Any], *errors: Type[BaseException]) -> Callable[[Any], str]:
    """A ``check=`` made of a parser that raises: '' when ``parse(value)`` returns, else
    ``': <its message>'`` for one of ``errors`` (the message reads ``parameter NAME: why``).

    So a value a library parser refuses (a project name, a parts list) is refused in
    declaration order, with the parser's own words, and the rule is written once.
    """
    def check(value: Any) -> str:
        try:
            parse(value)
        except errors as exc:
            return ': %s' % exc
        return ''
    return check


class _Required:
    def __repr__(self) -> str:
        return 'REQUIRED'


#: The default of a parameter that must be set.
REQUIRED = _Required()


class Values(Mapping):
    """The values a :class:`Declaration` read: ``values.name`` or ``values['name']``."""

    def __init__(self, values: Dict[str, Any]):
        self._values = dict(values)

    def __getattr__(self, name: str) -> Any:
        try:
            return self.__dict__['_values'][name]
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, name: str) -> Any:
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        return 'Values(%r)' % self._values


class Declaration:
    """Every parameter of one node.

    Args:
        node: the node's program (``detector.py``), as launch files name it in ``type``.
        parameters: the :class:`Parameter` entries, in the order the docs list them.
        doc: one line on the node for the docs.
        prefixes: name prefixes the node also reads, outside the list (a dict of
            parameters under one name, ``gains/``), for the launch-file check.
    """

    def __init__(self, node: str, parameters: Iterable[Parameter], doc: str = '',
                 prefixes: Tuple[str, ...] = ()):
        self.node, self.doc, self.prefixes = node, doc, tuple(prefixes)
        self.parameters = tuple(parameters)
        self._by_name: Dict[str, Parameter] = {}
        for p in self.parameters:
            if p.name in self._by_name:
                raise ValueError('%s: parameter %s is declared twice' % (node, p.name))
            self._by_name[p.name] = p

    @classmethod
    def combine(cls, node: str, groups: Iterable['Declaration'], doc: str = '') -> 'Declaration':
        """One node's declaration made of the groups its config builders read (the
        perception node: its source and MediaPipe settings, the skeleton, video time, ...).

        Raises:
            ValueError: a name declared in two groups.
        """
        groups = tuple(groups)
        return cls(node, [p for g in groups for p in g.parameters], doc,
                   tuple(prefix for g in groups for prefix in g.prefixes))

    def without(self, names: Iterable[str], node: str = '') -> 'Declaration':
        """This declaration less the parameters ``names``: a node that reads a shared group but
        a few of its parameters (the operator publisher: the holistic publisher's but its
        window and workers) declares exactly what it reads.

        Raises:
            ValueError: a name this declaration does not hold.
        """
        names = tuple(names)
        unknown = [n for n in names if n not in self._by_name]
        if unknown:
            raise ValueError('%s: no parameter %s to leave out' % (self.node, ', '.join(unknown)))
        return Declaration(node or self.node, [p for p in self.parameters if p.name not in names], self.doc,
                           self.prefixes)

    def __getitem__(self, name: str) -> Parameter:
        return self._by_name[name]

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def names(self) -> Tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    def global_names(self) -> Tuple[str, ...]:
        """The original project's global parameters (read as ``/name`` when ``~name`` is not set)."""
        return tuple(p.name for p in self.parameters if p.original)

    def default(self, name: str) -> Any:
        return self._by_name[name].default

    def declares(self, name: str) -> bool:
        """Whether a launch file may pass ``name`` to this node."""
        return name in self._by_name or any(name.startswith(prefix) for prefix in self.prefixes)

    def read(self, lookup: Lookup, names: Optional[Iterable[str]] = None) -> Values:
        """Every parameter (or those in ``names``) read through ``lookup`` and checked, in order.

        Raises:
            ParameterError: naming the first parameter with a bad value.
        """
        wanted = self.parameters if names is None else [self._by_name[n] for n in names]
        return Values({p.name: p.read(lookup) for p in wanted})

    def tunables(self, values: Mapping[str, Any],
                 maximum: Optional[Mapping[str, float]] = None) -> List[Tunable]:
        """The dynamic_reconfigure description of the tunable parameters, with the values in force.

        Args:
            values: name -> the value in force, for every tunable parameter.
            maximum: name -> an upper bound known only at run time (robot control's speeds
                are bounded by the robot's own limits), for a parameter declared without one.

        Raises:
            ValueError: a tunable parameter without finite bounds.
        """
        maximum = maximum or {}
        out = []
        for p in self.parameters:
            if not p.tunable:
                continue
            high = maximum.get(p.name, p.maximum)
            low = p.minimum
            if low is None or high is None or not (math.isfinite(low) and math.isfinite(high)):
                raise ValueError('%s: tunable %s needs finite bounds' % (self.node, p.name))
            out.append(Tunable(p.name, TUNABLE_KINDS[p.kind], values[p.name], low, high, p.doc))
        return out

    def tunable_names(self) -> Tuple[str, ...]:
        return tuple(p.name for p in self.parameters if p.tunable)

    def markdown(self) -> str:
        """The node's parameter table (Markdown), as ``docs/parameters.md`` shows it."""
        rows = ['| parameter | kind | default | bounds | unit | live | meaning |',
                '|---|---|---|---|---|---|---|']
        for p in self.parameters:
            rows.append('| `%s` | %s | %s | %s | %s | %s | %s |' % (
                p.name, p.kind, _default_text(p), p.bounds_text(), p.unit, 'yes' if p.tunable else '',
                _cell(p.doc)))
        return '\n'.join(rows)


def _cell(text: str) -> str:
    # A table cell: | splits cells and <name> reads as an HTML tag.
    return text.replace('|', '\\|').replace('<', '\\<').replace('>', '\\>')


def _default_text(p: Parameter) -> str:
    if p.default is REQUIRED:
        return '(required)'
    value = p.default
    if isinstance(value, bool):
        return '`%s`' % str(value).lower()
    if isinstance(value, (list, tuple)):
        return '`%s`' % ','.join(str(v) for v in value) if value else '`""`'
    if isinstance(value, dict):
        return '`{}`' if not value else '`%r`' % value
    if value == '':
        return '`""`'
    if isinstance(value, float) and math.isinf(value):
        return '`inf`'
    return '`%s`' % (value,)
