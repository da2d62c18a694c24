"""Fuzzing bundle files: a clear error or success, never a traceback.

Seeded and bounded (a fixed number of cases, each a few milliseconds; the whole file
runs in seconds). Every case is a damaged or forged ``.skbundle``: truncated archives,
flipped bytes, ``meta.json`` mutated (keys dropped, values of the wrong type, other
documents) with its checksums left stale or recomputed, huge members, broken
``SHA256SUMS``, foreign models. Each goes through ``bundle.load``, ``list_bundles``, and
the ``models list`` and ``predict`` commands; the only acceptable outcomes are a loaded
bundle or one ``BundleError`` line (exit 2 from the command, the file named). The last
test runs the real ``python -m sk_tracking models list`` over every fuzzed file.
"""

import hashlib
import io
import json
import os
import random
import subprocess
import sys
import time
import zipfile

import pytest
import synthetic

from sk_tracking import cli
from sk_tracking.data.dataset_writer import save_dataset
from sk_tracking.learning import bundle
from sk_tracking.learning import models_folder
from sk_tracking.learning import bundle_format
from sk_tracking.learning.training import train
from sk_tracking.perception.layout import Layout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEED = 20261216
N_CASES = 400
#: Safety net only: the cases above take about a second on this machine.
TIME_BUDGET_S = 60.0

ODD_VALUES = [None, True, 0, -1, 5, 1e308, float('nan'), '', 'pose', 'x' * 300, [], [1], ['pose', 'pose'],
              ['elbow'], ['right_hand'], {}, {'a': 1}, [[[]]], [None], {'motion': {}}]


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


@pytest.fixture(scope='module')
def good(tmp_path_factory):
    """(members of a good bundle, a CSV it can predict on)."""
    folder = tmp_path_factory.mktemp('good')
    ds = synthetic.dataset()
    path = bundle.Bundle.from_training(train(ds, algorithms='lr')).save(str(folder / 'good'))
    with zipfile.ZipFile(path) as z:
        members = {n: z.read(n) for n in z.namelist()}
    csv = save_dataset(str(folder / 'rows.csv'), ds.X[:5], ds.y[:5], Layout(('pose',)))
    return members, csv


def sums(members):
    return ''.join('%s  %s\n' % (hashlib.sha256(members[n]).hexdigest(), n)
                   for n in ('meta.json', 'model.skops')).encode()


def pack(members, method=zipfile.ZIP_DEFLATED):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, 'w', method) as z:
        for name, data in members:
            z.writestr(name, data)
    return buf.getvalue()


def mutate_meta(rng, meta):
    """A random edit of the metadata document."""
    kind = rng.randrange(5)
    if kind == 0:
        return rng.choice(ODD_VALUES)  # not an object at all
    meta = json.loads(json.dumps(meta))
    keys = sorted(meta)
    for _ in range(rng.randint(1, 3)):
        key = rng.choice(keys)
        if kind == 1:
            meta.pop(key, None)
        elif kind == 2:
            meta[key] = rng.choice(ODD_VALUES)
        elif kind == 3 and isinstance(meta.get('metrics'), dict):
            meta['metrics'][rng.choice(['accuracy', 'algorithm', 'settings', 'split'])] = rng.choice(ODD_VALUES)
        else:
            meta['format'] = rng.choice([1, 2, 3, '2', None])
    return meta


_HUGE = {}


def make_case(rng, members):
    """(description, bytes of a bundle file)."""
    meta = json.loads(members['meta.json'])
    kind = rng.randrange(9)
    if kind == 0:
        data = pack(sorted(members.items()))
        return 'truncated', data[:rng.randrange(len(data))]
    if kind == 1:
        data = bytearray(pack(sorted(members.items())))
        for _ in range(rng.randint(1, 8)):
            data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
        return 'flipped bytes', bytes(data)
    if kind in (2, 3):
        text = json.dumps(mutate_meta(rng, meta)).encode()
        edited = dict(members, **{'meta.json': text})
        if kind == 3:  # checksums recomputed: the schema has to catch it
            edited['SHA256SUMS'] = sums(edited)
        return 'meta mutated (%s)' % ('stale sums' if kind == 2 else 'consistent'), pack(sorted(edited.items()))
    if kind == 4:
        name = rng.choice(['meta.json', 'model.skops', 'SHA256SUMS'])
        if name not in _HUGE:  # built once: deflating 256 MB of spaces takes a while
            big = dict(members, **{name: b' ' * (bundle_format.MEMBER_LIMITS[name] + 1)})
            _HUGE[name] = pack(sorted(big.items()))
        return 'huge %s' % name, _HUGE[name]
    if kind == 5:
        lines = [rng.choice([b'', b'zz  meta.json', b'%s  model.skops' % (b'0' * 64), b'\xff\xfe', b'  ',
                             members['SHA256SUMS'].splitlines()[0]]) for _ in range(rng.randint(0, 3))]
        return 'bad sums', pack(sorted(dict(members, SHA256SUMS=b'\n'.join(lines)).items()))
    if kind == 6:
        model = rng.choice([b'', b'not a zip', members['model.skops'][:rng.randrange(len(members['model.skops']))],
                            pack([('schema.json', b'{"__class__": "os.system"}')], zipfile.ZIP_STORED)])
        forged = dict(members, **{'model.skops': model})
        forged['SHA256SUMS'] = sums(forged)
        return 'foreign model', pack(sorted(forged.items()))
    if kind == 7:
        extra = list(members.items()) + [(rng.choice(['meta.json', 'x.py', 'model.skops']), b'{}')]
        return 'extra member', pack(extra)
    missing = dict(members)
    del missing[rng.choice(sorted(missing))]
    return 'missing member', pack(sorted(missing.items()))


@pytest.fixture(scope='module')
def cases(good, tmp_path_factory):
    members, _ = good
    data_dir = str(tmp_path_factory.mktemp('fuzz'))
    os.makedirs(models_folder.models_dir(data_dir))
    import warnings
    rng = random.Random(SEED)
    out = []
    for i in range(N_CASES):
        with warnings.catch_warnings():
            warnings.simplefilter('ignore')  # zipfile warns about the duplicate names asked for
            description, data = make_case(rng, members)
        name = 'case_%03d' % i
        with open(os.path.join(models_folder.models_dir(data_dir), name + bundle.EXTENSION), 'wb') as f:
            f.write(data)
        out.append((name, description))
    return data_dir, out


def one_line(text):
    return text.strip() and '\n' not in text.strip() and 'Traceback' not in text


def test_load_gives_a_bundle_or_one_bundle_error(cases):
    import warnings
    data_dir, named = cases
    start, outcomes = time.monotonic(), {}
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')  # zipfile warns about the duplicate names it is given
        for name, description in named:
            try:
                loaded = bundle.load(name, data_dir)
                assert loaded.classes == ['GO', 'LEFT', 'STOP']
                outcome = 'loaded'
            except bundle.BundleError as exc:
                assert one_line(str(exc)), (description, str(exc))
                assert name in str(exc)
                outcome = 'refused'
            outcomes.setdefault(description, set()).add(outcome)
            assert time.monotonic() - start < TIME_BUDGET_S
    print('%d cases in %.1f s: %s' % (len(named), time.monotonic() - start, sorted(outcomes.items())))
    assert len(outcomes) == 11  # every kind of damage was tried
    for kind, seen in outcomes.items():
        if kind != 'meta mutated (consistent)':  # some edits leave a usable bundle
            assert seen == {'refused'}, kind


def test_list_bundles_lists_every_file_without_raising(cases):
    data_dir, named = cases
    entries = models_folder.list_bundles(data_dir)
    assert len(entries) == len(named)
    for entry in entries:
        assert (entry.meta is None) == bool(entry.error)
        assert entry.meta is not None or one_line(entry.error)


def test_the_commands_exit_0_or_2_with_one_line(cases, good, capsys):
    import warnings
    data_dir, named = cases
    _, csv = good
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        assert cli.main(['models', 'list', '--data-dir', data_dir, '--json']) == 0
        listed = json.loads(capsys.readouterr().out)
        assert len(listed) == len(named)
        for name, description in named:
            code = cli.main(['predict', '--model', name, '--data-dir', data_dir, '--csv', csv])
            err = capsys.readouterr().err
            assert code in (0, 2), description
            if code == 2:
                assert one_line(err) and err.startswith('sk_tracking predict: '), (description, err)


def test_the_real_models_list_command_over_every_fuzzed_file(cases):
    data_dir, named = cases
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get('PYTHONPATH', ''))
    out = subprocess.run([sys.executable, '-m', 'sk_tracking', 'models', 'list', '--data-dir', data_dir],
                         capture_output=True, text=True, timeout=120, env=env)
    assert out.returncode == 0, out.stderr[-3000:]
    assert 'Traceback' not in out.stderr
    assert len(out.stdout.strip().splitlines()) == len(named)
