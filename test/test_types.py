"""The type checker passes on the parts mypy.ini names (core/, control/, perception/).

mypy runs in this process through its API (no subprocess), with the configuration and
the cache of mypy.ini, so a second run reads the unchanged modules from the cache.
"""

import os

from mypy import api as mypy_api  # installed by make setup (requirements.txt): never skipped

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'mypy.ini')


def run_mypy(*args):
    """(report, errors, exit status) of mypy with mypy.ini, run from the package root."""
    here = os.getcwd()
    os.chdir(ROOT)  # mypy.ini names its files and cache relative to the root
    try:
        return mypy_api.run(['--config-file', CONFIG] + list(args))
    finally:
        os.chdir(here)


def test_the_checked_parts_have_no_finding():
    report, errors, status = run_mypy()
    assert status == 0, 'mypy (mypy.ini) found:\n%s%s' % (report, errors)
    assert 'Success: no issues found' in report


def test_the_configuration_checks_core_control_and_perception():
    import configparser
    config = configparser.ConfigParser()
    config.read(CONFIG)
    files = [f.strip() for f in config['mypy']['files'].split(',')]
    assert files == ['sk_tracking/core', 'sk_tracking/control', 'sk_tracking/perception']
    for part in ('core', 'perception', 'control'):
        assert config['mypy-sk_tracking.%s.*' % part].getboolean('check_untyped_defs')


def test_a_wrong_type_is_found(tmp_path):
    # The checker really checks: a module that passes a str where an int is declared fails.
    bad = tmp_path / 'bad.py'
    bad.write_text('def twice(n: int) -> int:\n    return 2 * n\n\n\ntwice("3")\n')
    report, _, status = run_mypy(str(bad))
    assert status == 1 and 'incompatible type "str"' in report, report
