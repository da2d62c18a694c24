"""The per-file time budget (test/file_budget.py) that keeps slow files out of make test-fast.

Runs pytest inside pytest (pytester) on a throw-away test folder whose files burn a known
amount of CPU, with a budget far below it.
"""

import configparser
import os

pytest_plugins = ['pytester']

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

BURN = '''
import time
import pytest

def burn(seconds):
    end = time.process_time() + seconds
    while time.process_time() < end:
        pass
'''


def run(pytester, *args):
    return pytester.runpytest('-p', 'file_budget', '-p', 'no:cacheprovider', '--file-budget-s', '0.3',
                              '--file-times', str(pytester.path / 'times.tsv'), *args)


def times(pytester):
    lines = (pytester.path / 'times.tsv').read_text().splitlines()
    header = lines[0].split('\t')
    return {row[0]: dict(zip(header, row)) for row in (line.split('\t') for line in lines[1:])}


def test_an_unmarked_file_over_budget_fails_the_run_and_is_named(pytester):
    pytester.makepyfile(test_heavy=BURN + 'def test_a():\n    burn(0.4)\n\ndef test_b():\n    burn(0.4)\n',
                        test_light=BURN + 'def test_c():\n    burn(0.01)\n')
    result = run(pytester)
    result.assert_outcomes(passed=3)
    assert result.ret != 0
    result.stdout.fnmatch_lines(['*over budget: test_heavy.py: its unmarked tests took*mark them*'])
    assert 'over budget: test_light.py' not in result.stdout.str()
    rows = times(pytester)
    assert rows['test_heavy.py']['verdict'] == 'over' and rows['test_heavy.py']['tests'] == '2'
    assert float(rows['test_heavy.py']['fast_cpu_s']) >= 0.7
    assert rows['test_light.py']['verdict'] == 'ok'


def test_a_module_fixture_counts_in_its_file(pytester):
    pytester.makepyfile(test_fixture=BURN + '@pytest.fixture(scope="module")\ndef costly():\n    burn(0.5)\n\n'
                        'def test_a(costly):\n    pass\n')
    result = run(pytester)
    assert result.ret != 0
    row = times(pytester)['test_fixture.py']
    assert row['verdict'] == 'over' and float(row['fast_cpu_s']) >= 0.5


def test_marked_tests_are_reported_not_judged(pytester):
    pytester.makepyfile(test_marked=BURN + 'pytestmark = pytest.mark.system\n\ndef test_a():\n    burn(0.5)\n',
                        test_mixed=BURN + '@pytest.mark.slow\ndef test_a():\n    burn(0.5)\n\n'
                        'def test_b():\n    pass\n')
    pytester.makeini('[pytest]\nmarkers =\n    system: x\n    slow: y\n')
    result = run(pytester)
    result.assert_outcomes(passed=3)
    assert result.ret == 0, result.stdout.str()
    rows = times(pytester)
    assert rows['test_marked.py']['verdict'] == 'ok' and float(rows['test_marked.py']['marked_cpu_s']) >= 0.5
    assert float(rows['test_mixed.py']['marked_cpu_s']) >= 0.5 > float(rows['test_mixed.py']['fast_cpu_s'])


def test_a_waiting_test_counts_by_wall_time(pytester):
    pytester.makepyfile(test_wait='import time\n\ndef test_a():\n    time.sleep(4.0)\n')
    result = run(pytester)  # 4 s > 10 x 0.3 s of wall, with almost no CPU
    assert result.ret != 0
    assert times(pytester)['test_wait.py']['verdict'] == 'over'


def test_the_suite_declares_both_markers_and_loads_the_budget():
    ini = configparser.ConfigParser()
    ini.read(os.path.join(ROOT, 'pytest.ini'))
    markers = [line.split(':')[0].strip() for line in ini['pytest']['markers'].strip().splitlines()]
    assert markers == ['system', 'slow']
    assert '-p file_budget' in ini['pytest']['addopts']

