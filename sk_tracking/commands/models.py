"""``models list``: the model bundles in the data directory, newest first."""

import json
import os

from sk_tracking.data import project
from sk_tracking.learning import bundle as bundles
from sk_tracking.learning import models_folder


def register(subparsers):
    p = subparsers.add_parser('models', help='list the model bundles in the data directory',
                              description='Checks the size, checksums and metadata of each bundle in '
                                          'DATA_DIR/models without loading its model, and lists classes, '
                                          'parts, algorithm, accuracy, per-frame cost and why the model '
                                          'was kept (--json adds the sha256 that '
                                          'model_sha256 / predict --sha256 compare against).')
    sub = p.add_subparsers(dest='action', metavar='ACTION')
    sub.required = True
    q = sub.add_parser('list', help='the bundles, newest first')
    q.add_argument('--data-dir', default=project.DEFAULT_DATA_DIR, help='default: %(default)s')
    q.add_argument('--json', action='store_true', help='print the list as JSON')
    q.set_defaults(func=run_list)


def summary(entry):
    """One bundle's listing entry (a ``models_folder.BundleEntry``) as a dict."""
    path, meta = entry.path, entry.meta
    name = os.path.basename(path)[:-len(bundles.EXTENSION)]
    if meta is None:
        return {'name': name, 'path': path, 'error': entry.error}
    metrics = meta.get('metrics') or {}
    return {'name': name, 'path': path, 'created': meta.get('created'), 'classes': meta['classes'],
            'parts': meta['parts'], 'features': meta['features'],
            'algorithm': metrics.get('algorithm'), 'accuracy': metrics.get('accuracy'),
            'predict_ms': metrics.get('predict_ms'), 'why': metrics.get('selection_reason'),
            'split': metrics.get('split'), 'source': meta.get('source'), 'format': meta['format'],
            'sha256': entry.sha256, 'notes': entry.notes}


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def run_list(args):
    entries = [summary(e) for e in models_folder.list_bundles(args.data_dir)]
    if args.json:
        print(json.dumps(entries, indent=1))
        return 0
    if not entries:
        print('no bundles in %s' % models_folder.models_dir(args.data_dir))
        return 0
    for e in entries:
        if 'error' in e:
            print('%-20s  (unusable: %s)' % (e['name'], e['error']))
            continue
        accuracy = '%.3f' % e['accuracy'] if _is_number(e['accuracy']) else '-'
        cost = '%.2f ms/frame' % e['predict_ms'] if _is_number(e['predict_ms']) else '- ms/frame'
        print('%-20s  %s  %-3s %s  %s  %s  classes: %s%s%s' % (
            e['name'], e['created'] or '-', e['algorithm'] or '-', accuracy, cost, ','.join(e['parts']),
            ', '.join(e['classes']), '  (format 1: retrain)' if e['format'] == 1 else '',
            '  kept: %s' % e['why'] if e['why'] else ''))
    return 0
