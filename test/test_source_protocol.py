"""One source protocol: every kind of source is a FrameSource, opened through one registry
of prefixes, and no module tells sources apart by asking what attributes they have."""

import ast
import os

from sk_tracking.perception import source_registry
from sk_tracking.perception.image_folder_source import ImageFolderSource
from sk_tracking.perception.performance import PerformanceSource
from sk_tracking.perception.sources import PULL, PUSH, FrameSource
from sk_tracking.perception.video_source import VideoCaptureSource
from sk_tracking.ros import source_openers  # noqa: F401  (registers topic:, compressed:, bag:)
from sk_tracking.ros.bag_source import BagHolisticSource, BagImageSource
from sk_tracking.ros.image_source import ImageTopicSource

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: The protocol's attributes: a caller reads them from any source.
PROTOCOL = ('delivery', 'live', 'still_images', 'recorded_clock', 'landmark_messages', 'frame_size', 'ended',
            'dropped', 'rejections', 'description')


def test_every_kind_of_source_follows_the_protocol():
    for kind in (VideoCaptureSource, ImageFolderSource, PerformanceSource, BagImageSource, BagHolisticSource,
                 ImageTopicSource):
        assert issubclass(kind, FrameSource), kind
        assert all(hasattr(kind, name) for name in PROTOCOL), kind
        assert kind.delivery in (PULL, PUSH)
    assert ImageTopicSource.delivery == PUSH and ImageTopicSource.live
    assert ImageFolderSource.still_images and not VideoCaptureSource.still_images


def test_every_prefix_has_one_opener_in_the_registry():
    prefixes = [o.prefix for o in source_registry.registered_sources()]
    assert prefixes == sorted(set(prefixes))
    assert {'bag:', 'camera:', 'compressed:', 'performance:', 'topic:'} <= set(prefixes)


def _source_name(node):
    """'source' / 'self.source' / 'frame_source' when ``node`` names a source, else ''."""
    text = ast.unparse(node)
    return text if text.split('.')[-1].endswith('source') else ''


def sniffing(path):
    """(line, code) of every hasattr/getattr-with-default/isinstance on a source in ``path``."""
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.args):
            continue
        name = node.func.id
        if (name == 'hasattr' or (name == 'getattr' and len(node.args) == 3) or name == 'isinstance') \
                and _source_name(node.args[0]):
            if name == 'isinstance' and 'Source' not in ast.unparse(node.args[1]):
                continue
            yield node.lineno, ast.unparse(node)


def test_no_module_tells_sources_apart_by_their_attributes():
    wrong = []
    for folder in ('sk_tracking', 'scripts'):
        for base, _, files in os.walk(os.path.join(ROOT, folder)):
            for name in sorted(files):
                if name.endswith('.py') or folder == 'scripts':
                    path = os.path.join(base, name)
                    try:
                        found = list(sniffing(path))
                    except SyntaxError:
                        continue  # not Python
                    wrong += ['%s:%d %s' % (os.path.relpath(path, ROOT), line, code) for line, code in found]
    assert not wrong, 'read the FrameSource protocol instead:\n' + '\n'.join(wrong)
