"""Every exception class of the package belongs to exactly one family of
sk_tracking.core.errors (configuration, data, model, runtime), no two share a name, and
the families keep the built-in bases callers catch."""

import collections
import errno
import importlib
import importlib.util
import inspect
import os
import pkgutil

import pytest

import sk_tracking
from sk_tracking import cli
from sk_tracking.commands import CommandError
from sk_tracking.commands import bags as command_bags
from sk_tracking.core import errors, files
from sk_tracking.core.errors import ConfigurationError, DataError, ModelError, RuntimeFailure

FAMILIES = (ConfigurationError, DataError, ModelError, RuntimeFailure)

#: Modules other engineers are splitting now (issue #25) whose exception classes are not
#: checked yet: the lead empties this after merging them; it only shrinks (empty: control/rccar's
#: CommandError is RcCommandFormatError, a DataError).
PENDING = frozenset()
#: The only modules PENDING may name: the five being split.
PENDING_MODULES = {'sk_tracking.control.drone', 'sk_tracking.control.rccar', 'sk_tracking.control.pan_tilt',
                   'sk_tracking.learning.detection', 'sk_tracking.people.arbiter'}


def package_exceptions():
    """``{'module.Class': class}`` of every exception class the package's modules define (warnings aside)."""
    found = {}
    for info in pkgutil.walk_packages(sk_tracking.__path__, 'sk_tracking.'):
        if info.name.endswith('.__main__'):  # runs the command line
            continue
        module = importlib.import_module(info.name)
        for cls in vars(module).values():
            if inspect.isclass(cls) and issubclass(cls, BaseException) and cls.__module__ == module.__name__ \
                    and not issubclass(cls, Warning):
                found['%s.%s' % (cls.__module__, cls.__qualname__)] = cls
    return found


@pytest.fixture(scope='module')
def exceptions():
    return package_exceptions()


def family_problem(cls):
    """Why ``cls`` is not in exactly one family, or ''."""
    if cls in FAMILIES:
        return ''
    families = [f.__name__ for f in FAMILIES if issubclass(cls, f)]
    if len(families) != 1:
        return 'derives from %s' % (' and '.join(families) or 'no family')
    return ''


def test_the_walk_finds_the_package_exceptions(exceptions):
    # A walk that imported nothing would pass every check below.
    assert len(exceptions) > 50
    for name in ('sk_tracking.core.params.ParameterError', 'sk_tracking.learning.bundle_format.BundleError',
                 'sk_tracking.ros.image_source.TopicImageError', 'sk_tracking.perception.worker_pool.WorkerDiedError'):
        assert name in exceptions


def checked(exceptions):
    """The exceptions outside the PENDING modules."""
    return {name: cls for name, cls in exceptions.items() if cls.__module__ not in PENDING}


def duplicates(exceptions):
    """``{class name: [modules]}`` of the names more than one module uses."""
    where = collections.defaultdict(list)
    for cls in exceptions.values():
        where[cls.__name__].append(cls.__module__)
    return {name: sorted(modules) for name, modules in where.items() if len(modules) > 1}


def test_every_exception_class_derives_from_exactly_one_family(exceptions):
    wrong = ['%s %s' % (name, family_problem(cls)) for name, cls in sorted(checked(exceptions).items())
             if family_problem(cls)]
    assert not wrong, 'give each one family of sk_tracking.core.errors:\n' + '\n'.join(wrong)


def test_no_two_exception_classes_share_a_name(exceptions):
    twice = duplicates(checked(exceptions))
    assert not twice, 'rename one of each: %s' % twice


def test_pending_only_shrinks(exceptions):
    assert PENDING <= PENDING_MODULES
    for module in sorted(PENDING):
        assert importlib.util.find_spec(module) is not None, 'no module %s: remove it from PENDING' % module
        mine = {name: cls for name, cls in exceptions.items() if cls.__module__ == module}
        shared = {name for name, modules in duplicates(exceptions).items() if module in modules}
        assert any(family_problem(cls) for cls in mine.values()) or shared, \
            'every exception class of %s is in one family with a name of its own: remove it from PENDING' % module


def test_the_checks_catch_a_class_outside_the_families_and_one_in_two():
    class Loose(ValueError):
        pass

    class Both(DataError, ConfigurationError):
        pass

    assert family_problem(Loose) == 'derives from no family'
    assert family_problem(Both) == 'derives from ConfigurationError and DataError'
    assert family_problem(errors.ConfigurationError) == ''


@pytest.mark.parametrize('family, builtin', [(ConfigurationError, ValueError), (DataError, ValueError),
                                             (ModelError, ValueError), (RuntimeFailure, RuntimeError)])
def test_the_families_keep_the_builtin_bases_callers_catch(family, builtin):
    assert issubclass(family, builtin)
    assert not any(issubclass(family, other) for other in FAMILIES if other is not family)


def test_file_refusals_stay_oserrors_with_their_strerror(tmp_path):
    fifo = tmp_path / 'fifo'
    os.mkfifo(str(fifo))
    with pytest.raises(OSError) as info:
        files.open_regular(str(fifo))
    assert isinstance(info.value, files.NotRegularFileError) and isinstance(info.value, DataError)
    assert info.value.errno == errno.EINVAL and 'FIFO' in info.value.strerror
    big = tmp_path / 'big'
    big.write_bytes(b'x' * 10)
    with pytest.raises(OSError) as info:
        files.read_bytes(str(big), 5)
    assert isinstance(info.value, files.FileTooLargeError) and info.value.errno == errno.EFBIG


def test_the_source_family_is_runtime_and_a_bad_source_value_configuration():
    from sk_tracking.perception.performance import PerformanceError
    from sk_tracking.perception.source_registry import SourceParameterError
    from sk_tracking.perception.sources import SourceError
    from sk_tracking.perception.worker_pool import StartCancelled, WorkerError
    for cls in (SourceError, PerformanceError, WorkerError, StartCancelled):
        assert issubclass(cls, RuntimeFailure) and issubclass(cls, RuntimeError)
    assert issubclass(SourceParameterError, ConfigurationError) and not issubclass(SourceParameterError, SourceError)


def test_a_bag_that_cannot_be_read_is_data_and_a_missing_topic_configuration():
    from sk_tracking.data.bags import BagError, BagTopicError
    assert issubclass(BagError, DataError) and not issubclass(BagError, RuntimeFailure)
    assert issubclass(BagTopicError, ConfigurationError) and not issubclass(BagTopicError, BagError)


def test_a_model_that_does_not_fit_its_data_is_a_model_error():
    from sk_tracking.learning.bundle import LayoutMismatchError
    from sk_tracking.learning.bundle_format import BundleError
    assert issubclass(LayoutMismatchError, BundleError) and issubclass(LayoutMismatchError, ModelError)
    assert issubclass(LayoutMismatchError, ValueError)  # the detector's build takes a ValueError as a bad parameter


def test_the_command_line_prints_any_configuration_error_in_one_line(monkeypatch, capsys):
    from sk_tracking.perception.source_registry import SourceParameterError

    def refuse(args):
        raise SourceParameterError('parameter source: unknown prefix nope: in %r' % 'nope:x')

    monkeypatch.setattr(cli, 'check_common', refuse)
    assert cli.main(['models', 'list']) == 2
    assert capsys.readouterr().err == "sk_tracking models: parameter source: unknown prefix nope: in 'nope:x'\n"


def test_a_command_error_keeps_its_exit_status(monkeypatch, capsys):
    def fail(args):
        raise CommandError('out.csv: disk full', status=1)

    monkeypatch.setattr(cli, 'check_common', fail)
    assert cli.main(['models', 'list']) == 1
    assert capsys.readouterr().err == 'sk_tracking models: out.csv: disk full\n'


def test_the_offline_commands_turn_a_missing_bag_topic_into_one_line(monkeypatch):
    from sk_tracking.data import bags
    from sk_tracking.data.bags import BagTopicError

    def missing(*args):
        raise BagTopicError('run.bag has no sk_tracking/Holistic topic /H (it has: /odom)')
        yield  # a generator, as bags.read_bag is

    monkeypatch.setattr(bags, 'read_bag', missing)
    with pytest.raises(CommandError, match='has no sk_tracking/Holistic topic'):
        list(command_bags.read_bag('run.bag', '/H'))
