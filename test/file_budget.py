"""pytest plugin: a time budget per test file for the tests that ``make test-fast`` runs.

``make test-fast`` runs every test not marked ``system`` or ``slow`` (pytest.ini). So that a
slow new file cannot land there unnoticed, this plugin adds up, per test file, the time of
its unmarked tests (set-up and teardown included, so a module fixture's cost counts) and
fails the run when a file's unmarked tests take more than the budget:

- CPU seconds (this process and the children it waited for: a ``subprocess.run`` counts)
  over ``--file-budget-s`` (default 10), or
- wall seconds over ``WALL_FACTOR`` times the budget (a test that only waits, e.g. on a
  server it started, uses no CPU of its own but still holds up the run).

CPU time hardly grows on a busy machine, which keeps the check honest beside other work;
the wall bound is loose for the same reason. Marked tests are reported, never judged.

``--file-times=PATH`` writes every file's figures as TSV (tools/run_tests.sh counts the
``over`` rows as failures); the terminal summary shows the slowest files. Works under
pytest-xdist too: each worker measures CPU and sends it with its reports.
"""

import collections
import os
import resource
import time

import pytest

MARKERS = ('system', 'slow')
DEFAULT_BUDGET_S = 10.0
WALL_FACTOR = 10.0
CPU_PROPERTY = 'cpu_s'
SHOWN = 10


def cpu_now():
    """CPU seconds of this process and of its waited-for children so far."""
    own = time.process_time()
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own + kids.ru_utime + kids.ru_stime


class FileTimes:
    """Wall and CPU seconds per test file, marked and unmarked tests apart."""

    def __init__(self):
        self.files = collections.defaultdict(lambda: {'tests': 0, 'fast_wall': 0.0, 'fast_cpu': 0.0,
                                                      'marked_wall': 0.0, 'marked_cpu': 0.0})

    def add(self, path, marked, wall_s, cpu_s, new_test):
        row = self.files[path]
        kind = 'marked' if marked else 'fast'
        row[kind + '_wall'] += wall_s
        row[kind + '_cpu'] += cpu_s
        if new_test:
            row['tests'] += 1

    def verdicts(self, budget_s):
        """(path, row, verdict) for every file, slowest first; verdict 'over' or 'ok'."""
        out = []
        for path, row in self.files.items():
            over = row['fast_cpu'] > budget_s or row['fast_wall'] > WALL_FACTOR * budget_s
            out.append((path, row, 'over' if over else 'ok'))
        out.sort(key=lambda r: -(r[1]['fast_wall'] + r[1]['marked_wall']))
        return out


class FileBudget:
    def __init__(self, config):
        self.config = config
        self.budget_s = config.getoption('file_budget_s')
        self.times_path = config.getoption('file_times')
        self.times = FileTimes()
        self.over = []

    # --- where the test runs (a worker under xdist) ---------------------------------

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_protocol(self, item):
        item._budget_cpu0 = cpu_now()
        yield

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_makereport(self, item, call):
        outcome = yield
        if call.when == 'teardown' and hasattr(item, '_budget_cpu0'):
            outcome.get_result().user_properties.append((CPU_PROPERTY, round(cpu_now() - item._budget_cpu0, 3)))

    # --- where the results meet (the controller under xdist) ------------------------

    def pytest_runtest_logreport(self, report):
        marked = any(m in report.keywords for m in MARKERS)
        cpu_s = sum(v for k, v in report.user_properties if k == CPU_PROPERTY) if report.when == 'teardown' else 0.0
        self.times.add(report.nodeid.split('::')[0], marked, report.duration, cpu_s, report.when == 'setup')

    @pytest.hookimpl(trylast=True)
    def pytest_sessionfinish(self, session):
        rows = self.times.verdicts(self.budget_s)
        self.over = [(path, row) for path, row, verdict in rows if verdict == 'over']
        if self.times_path:
            os.makedirs(os.path.dirname(os.path.abspath(self.times_path)), exist_ok=True)
            with open(self.times_path, 'w') as f:
                f.write('file\ttests\tfast_wall_s\tfast_cpu_s\tmarked_wall_s\tmarked_cpu_s\tverdict\n')
                for path, row, verdict in rows:
                    f.write('%s\t%d\t%.2f\t%.2f\t%.2f\t%.2f\t%s\n' % (
                        path, row['tests'], row['fast_wall'], row['fast_cpu'], row['marked_wall'],
                        row['marked_cpu'], verdict))
        if self.over and session.exitstatus == 0:
            session.exitstatus = pytest.ExitCode.TESTS_FAILED

    def pytest_terminal_summary(self, terminalreporter):
        rows = self.times.verdicts(self.budget_s)
        if not rows:
            return
        tr = terminalreporter
        tr.write_sep('=', 'slowest test files (wall s / CPU s; budget for unmarked tests: %.0f s CPU, %.0f s wall)'
                     % (self.budget_s, WALL_FACTOR * self.budget_s))
        for path, row, verdict in rows[:SHOWN]:
            tr.write_line('%7.1f %7.1f  unmarked %6.1f / %6.1f  %s%s' % (
                row['fast_wall'] + row['marked_wall'], row['fast_cpu'] + row['marked_cpu'],
                row['fast_wall'], row['fast_cpu'], path, '  OVER BUDGET' if verdict == 'over' else ''))
        for path, row in self.over:
            tr.write_line('over budget: %s: its unmarked tests took %.1f s CPU, %.1f s wall; make them faster '
                          'or mark them pytest.mark.system / pytest.mark.slow (HACKING.md, "Tests")'
                          % (path, row['fast_cpu'], row['fast_wall']), red=True)


def pytest_addoption(parser):
    group = parser.getgroup('file budget')
    group.addoption('--file-budget-s', type=float,
                    default=float(os.environ.get('SK_TRACKING_FILE_BUDGET_S', DEFAULT_BUDGET_S)),
                    help='CPU seconds the unmarked tests of one file may take (wall: %g times that)' % WALL_FACTOR)
    group.addoption('--file-times', default=None, help='write per-file wall and CPU seconds here (TSV)')


def pytest_configure(config):
    config.pluginmanager.register(FileBudget(config), 'file_budget_times')
