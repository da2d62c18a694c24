"""A small seeded fuzz of the CLI's file inputs: a clear error or success, never a traceback.

Mutated dataset CSVs, metadata JSONs and labels CSVs go through ``dataset info``,
``dataset validate``, ``train`` and ``record --labels`` in-process (``cli.main``): the only
way out is an exit status of 0, 1 or 2; any exception escaping main is a bug in the
input checks. Bounded in time (a few seconds) and seeded, so a failure repeats.
"""

import json
import os
import random
import time

import pytest
import synthetic

from sk_tracking import cli
from sk_tracking.perception.layout import Layout

#: Another seed or a longer budget explores further: SK_FUZZ_SEED=1 SK_FUZZ_BUDGET_S=60.
SEED = int(os.environ.get('SK_FUZZ_SEED', 20261216))
BUDGET_S = float(os.environ.get('SK_FUZZ_BUDGET_S', 6.0))
SPECIAL_CELLS = ['nan', 'inf', '-inf', '1e308', '-1e308', '', ' ', '0x10', '1_0', '"', '""', 'é', '\x00',
                 '1e-320', '-0', '+5', '٣', 'NaN', '1,2', '\r']
SPECIAL_BYTES = [b'\x00', b'\xff', b'\xef\xbb\xbf', b'\r', b'\n', b'"', b',', b'\xe9', b'\x1b', b'\r\n']


def mutate_bytes(rng, data):
    """One to three random edits of a file's bytes."""
    data = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        op = rng.randrange(6)
        pos = rng.randrange(len(data) + 1)
        if op == 0 and data:          # flip a byte
            data[min(pos, len(data) - 1)] = rng.randrange(256)
        elif op == 1:                 # insert a special byte sequence
            data[pos:pos] = rng.choice(SPECIAL_BYTES)
        elif op == 2:                 # delete a chunk
            del data[pos:pos + rng.randint(1, 200)]
        elif op == 3:                 # truncate
            del data[pos:]
        elif op == 4:                 # duplicate a chunk
            data[pos:pos] = data[pos:pos + rng.randint(1, 400)]
        else:                         # swap two lines
            lines = bytes(data).split(b'\n')
            if len(lines) > 2:
                i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
                lines[i], lines[j] = lines[j], lines[i]
            data = bytearray(b'\n'.join(lines))
    return bytes(data)


def mutate_cells(rng, text):
    """Replaces a few CSV cells with special values."""
    lines = text.split('\n')
    for _ in range(rng.randint(1, 4)):
        i = rng.randrange(len(lines))
        cells = lines[i].split(',')
        cells[rng.randrange(len(cells))] = rng.choice(SPECIAL_CELLS)
        lines[i] = ','.join(cells)
    return '\n'.join(lines)


def mutate_meta(rng, meta):
    """Metadata with a key removed or a value of another type."""
    meta = json.loads(json.dumps(meta))
    targets = [meta] + [s for s in meta.get('sources', []) if isinstance(s, dict)]
    target = rng.choice(targets)
    key = rng.choice(sorted(target) + ['kind', 'n_frames'])
    if rng.random() < 0.3:
        target.pop(key, None)
    else:
        target[key] = rng.choice([None, -1, 0, 10 ** 12, 'x', [], {}, ['pose', 'tail'], 1.5, True, 'motion',
                                  [{'name': 'a'}], {'A': 'many'}])
    return meta


def run(capsys, argv):
    """main(argv) must return 0, 1 or 2 with no traceback; returns (status, stderr)."""
    try:
        status = cli.main(argv)
    except SystemExit as exc:  # argparse only; the argv here are always well formed
        pytest.fail('SystemExit(%r) from %r' % (exc.code, argv))
    except Exception as exc:  # noqa: BLE001 - the point of the test: nothing may escape
        pytest.fail('%s escaped main(%r): %s' % (type(exc).__name__, argv, exc))
    out = capsys.readouterr()
    assert status in (0, 1, 2), (status, argv)
    assert 'Traceback' not in out.err + out.out
    if status == 2:
        assert out.err.strip(), 'exit 2 without a message: %r' % argv
    return status, out.err


@pytest.fixture(scope='module')
def originals(tmp_path_factory):
    folder = str(tmp_path_factory.mktemp('fuzz_originals'))
    csv_path = synthetic.write_project(folder, 'p', layout=Layout(('right_hand',)), per_class=6, n_sources=2)
    with open(csv_path, 'rb') as f:
        csv_bytes = f.read()
    with open(csv_path[:-4] + '.json') as f:
        meta = json.load(f)
    labels = b'start_s,end_s,class\n0,0.5,A\n0.5,1.0,B\n2,3,A\n'
    return csv_bytes, meta, labels


@pytest.mark.system
def test_fuzzed_dataset_files_give_a_clear_error_or_success(tmp_path, capsys, originals):
    csv_bytes, meta, _ = originals
    rng = random.Random(SEED)
    deadline = time.monotonic() + BUDGET_S
    statuses = []
    case = 0
    while time.monotonic() < deadline and case < 400 * max(1, BUDGET_S / 6.0):
        case += 1
        folder = tmp_path / ('c%d' % case)
        folder.mkdir()
        csv_path = str(folder / 'p.csv')
        kind = rng.randrange(3)
        data = csv_bytes
        doc = meta
        if kind == 0:
            data = mutate_bytes(rng, csv_bytes)
        elif kind == 1:
            data = mutate_cells(rng, csv_bytes.decode()).encode('utf-8', 'surrogatepass')
        else:
            doc = mutate_meta(rng, meta)
        with open(csv_path, 'wb') as f:
            f.write(data)
        with open(csv_path[:-4] + '.json', 'w') as f:
            if rng.random() < 0.1:
                f.write(json.dumps(doc)[:rng.randrange(1, 60)])  # a torn metadata file
            else:
                json.dump(doc, f)
        statuses.append(run(capsys, ['dataset', 'info', csv_path])[0])
        statuses.append(run(capsys, ['dataset', 'validate', csv_path])[0])
        if case % 8 == 0:  # training is the slow one
            statuses.append(run(capsys, ['train', '--csv', csv_path, '--data-dir', str(folder),
                                         '--algorithms', 'lr', '--no-progress', '--confusion-png', ''])[0])
    print('%d fuzzed dataset cases, exit statuses %s' % (case, {s: statuses.count(s) for s in set(statuses)}))
    assert case >= 15, 'too few cases in the time budget to mean anything'
    assert {1, 2} <= set(statuses), 'the mutations should produce both findings and refusals'


@pytest.mark.system
def test_fuzzed_labels_files_give_a_clear_error(tmp_path, capsys, originals):
    _, _, labels = originals
    rng = random.Random(SEED + 1)
    deadline = time.monotonic() + BUDGET_S / 2
    missing_video = str(tmp_path / 'no_such_video.mp4')
    case = 0
    while time.monotonic() < deadline and case < 300 * max(1, BUDGET_S / 6.0):
        case += 1
        path = str(tmp_path / ('labels%d.csv' % case))
        data = mutate_bytes(rng, labels) if rng.random() < 0.6 else \
            mutate_cells(rng, labels.decode()).encode('utf-8', 'surrogatepass')
        with open(path, 'wb') as f:
            f.write(data)
        # The labels are read before the source is opened: a bad file is reported as such,
        # a good one reaches the missing video. Either way one line, exit 2, nothing written.
        status, err = run(capsys, ['record', '--source', missing_video, '--labels', path, '--project', 'p',
                                   '--data-dir', str(tmp_path / 'data')])
        assert status == 2 and len(err.strip().splitlines()) == 1, err
    assert case >= 30
    assert not os.path.exists(str(tmp_path / 'data' / 'p.csv'))
