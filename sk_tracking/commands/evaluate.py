"""``evaluate SOURCE --labels LABELS.csv (--rules NAME | --model NAME)``: how a rule set or a
model does on labelled frames, before it drives a robot.

SOURCE is a video, an image folder or a bag. Frames are timed by the source and
labelled by LABELS.csv (``start_s,end_s,class``, the format of ``record --labels``):

- a video: frame index / the video's frame rate;
- an image folder: the images in name order, image i at i / ``--fps`` seconds (default
  1: image i lies in the span from i to i+1 s, so ``0,3,GO`` labels the first three);
- a bag: message time (header stamp; the bag's receive time when the stamp is zero)
  minus the first message's, on ``--topic``: sensor_msgs/Image or CompressedImage
  (MediaPipe runs on them) or sk_tracking/Holistic (landmarks as recorded: no
  MediaPipe). Without ``--topic`` the bag's only Holistic topic, else its only image topic.

Printed: per class and overall the labelled frames, those in which nobody was found
(counted apart: neither right nor wrong), right, wrong and the per-frame accuracy
(right / frames with a person), then the confusion matrix (rows expected, columns found,
"nothing" for a person with no class). ``--json FILE`` writes the same figures;
``--contact-sheet FILE.png`` a grid of the misread frames with expected and found drawn
on them. Output paths are relative to ``--data-dir`` and must stay inside it (unless
``--allow-outside``), and may not be one of the inputs.
"""

import json
import os
import sys

from sk_tracking.commands import bags
from sk_tracking.commands.bags import HOLISTIC_TYPE, IMAGE_TYPES
from sk_tracking.core import paths
from sk_tracking.data import project
from sk_tracking.data.span_labels import LabelsError, SpanLabels
from sk_tracking.learning import bundle as bundles
from sk_tracking.learning import contact_sheet, evaluation
from sk_tracking.learning.detector_parameters import DEFAULT_THRESHOLD
from sk_tracking.perception.image_messages import ImageConversionError, image_from_message
from sk_tracking.perception.landmark_detector import SOLUTIONS, LandmarkDetector, PerceptionError
from sk_tracking.perception.layout import Layout, LayoutError
from sk_tracking.perception.source_registry import open_source
from sk_tracking.perception.sources import SourceError
from sk_tracking.rules.frame_rules import FRAME_RULES

#: Most tiles a contact sheet shows (the first misread frames); the JSON lists every one.
DEFAULT_MAX_TILES = 100


def register(subparsers):
    p = subparsers.add_parser('evaluate', help='per-frame accuracy of a rule set or model on a labelled video, '
                                               'folder or bag',
                              description=__doc__.split('\n\n', 1)[1],
                              formatter_class=__import__('argparse').RawDescriptionHelpFormatter)
    p.add_argument('source', help='a video file, a folder of images, or a .bag')
    p.add_argument('--labels', help='LABELS.csv of start_s,end_s,class rows (required)')
    p.add_argument('--rules', help='a rule set: %s' % '; '.join('%s: %s' % (k, v.help) for k, v in FRAME_RULES.items()))
    p.add_argument('--model', help='a trained bundle: name in DATA_DIR/models, or a path')
    p.add_argument('--data-dir', default=project.DEFAULT_DATA_DIR, help='default: %(default)s')
    p.add_argument('--allow-outside', action='store_true',
                   help='load the bundle from, and write outputs to, outside the data directory')
    p.add_argument('--threshold', type=float, default=DEFAULT_THRESHOLD,
                   help="a model's minimum probability, below which it finds nothing (default %(default)s, "
                        "the detector's)")
    p.add_argument('--solution', choices=SOLUTIONS, default=None,
                   help="MediaPipe solution (default: the rule set's, or the smallest that gives the model's parts)")
    p.add_argument('--mirrored', action='store_true', help='the input is a mirrored selfie view')
    p.add_argument('--roi', default='', help='videos and folders: crop x,y,w,h in pixels before MediaPipe')
    p.add_argument('--fps', type=float, default=1.0,
                   help='an image folder: images per second of label time (default %(default)s)')
    p.add_argument('--topic', help='bag topic (Image, CompressedImage or sk_tracking/Holistic)')
    p.add_argument('--json', dest='json_path', metavar='FILE', help='write the figures as JSON here')
    p.add_argument('--contact-sheet', metavar='FILE.png', help='write a grid of the misread frames here')
    p.add_argument('--max-tiles', type=int, default=DEFAULT_MAX_TILES,
                   help='most misread frames on the contact sheet (default %(default)s)')
    p.set_defaults(func=run)


def is_bag(path):
    return str(path).lower().endswith('.bag') and os.path.isfile(path)


def bag_frames(path, topic, detector_factory):
    """The :class:`evaluation.FrameInput` stream of a bag's image or Holistic topic.

    Args:
        path: the .bag file.
        topic: the topic, or None for the only Holistic (else image) topic.
        detector_factory: callable returning an open LandmarkDetector, called once at the
            first image that is looked at (a Holistic topic needs none).

    Raises:
        CommandError: when the bag cannot be read or has no such topic.
    """
    layouts = {}
    detector = []
    t0 = None
    try:
        for index, (kind, t_s, msg) in enumerate(bags.read_bag(path, topic, ((HOLISTIC_TYPE,), IMAGE_TYPES))):
            t0 = t_s if t0 is None else t0
            if kind == HOLISTIC_TYPE:
                def observe(msg=msg):
                    parts = tuple(msg.parts)
                    try:
                        layout = layouts.get(parts) or layouts.setdefault(parts, Layout(parts))
                        landmarks = layout.unpack(msg.H_Key, list(msg.present))
                    except LayoutError as exc:  # a malformed message: nobody to judge, said why
                        return evaluation.Observation(None, {}, msg.width, msg.height, None, 'malformed: %s' % exc)
                    return evaluation.Observation(layout, landmarks, msg.width, msg.height, None)
            else:
                def observe(msg=msg):
                    image = image_from_message(msg)
                    if not detector:
                        detector.append(detector_factory())
                    detection = detector[0].process(image)
                    return evaluation.Observation(detector[0].layout, detection.landmarks, detection.width,
                                                  detection.height, image)
            yield evaluation.FrameInput(index, t_s - t0, observe)
    finally:
        if detector:
            detector[0].close()


def output_paths(args, inputs):
    """The checked output paths (json, sheet); raises CommandError for a bad or clashing one."""
    from sk_tracking.commands import CommandError
    data_dir = project.expand_data_dir(args.data_dir)
    out = {}
    for key, value, what in (('json', args.json_path, 'evaluation JSON'),
                             ('sheet', args.contact_sheet, 'contact sheet')):
        if value is None:
            continue
        try:
            out[key] = paths.writable_path(value, data_dir, args.allow_outside, what=what)
        except paths.PathError as exc:
            raise CommandError(str(exc)) from None
        for name, path in inputs:
            real = os.path.realpath(path)
            if out[key] == real or (os.path.isdir(real) and out[key].startswith(real + os.sep)):
                raise CommandError('the %s %s would overwrite %s the %s %s: choose another file'
                                   % (what, out[key], 'a file in' if os.path.isdir(real) else '', name, path))
    if 'json' in out and out.get('json') == out.get('sheet'):
        raise CommandError('the evaluation JSON and the contact sheet must be two files, got %s twice' % out['json'])
    try:  # never a project's dataset or metadata, nor a model bundle (data.project's one check)
        project.check_outputs([('evaluation JSON', out.get('json')), ('contact sheet', out.get('sheet'))], data_dir,
                              inputs=[path for _, path in inputs])
    except project.OutputConflictError as exc:
        raise CommandError(str(exc)) from None
    return out.get('json'), out.get('sheet')


def load_judge(args):
    """(judge, solution, parts, what, model path or None) from --rules / --model."""
    from sk_tracking.commands import CommandError
    from sk_tracking.commands.predict import smallest_solution
    if bool(args.rules) == bool(args.model):
        raise CommandError('give exactly one of --rules %s or --model NAME' % '|'.join(FRAME_RULES))
    if args.rules:
        if args.rules not in FRAME_RULES:
            raise CommandError('unknown rule set %r: choose one of %s' % (args.rules, ', '.join(FRAME_RULES)))
        rules = FRAME_RULES[args.rules]
        return rules, args.solution or rules.solution, rules.parts, 'rules %s' % args.rules, None
    if not 0.0 <= args.threshold <= 1.0:
        raise CommandError('--threshold must be within [0, 1], got %g' % args.threshold)
    try:
        bundle = bundles.load(args.model, args.data_dir, allow_outside=args.allow_outside)
    except bundles.BundleError as exc:
        raise CommandError(str(exc)) from None
    for warning in bundles.version_warnings(bundle):
        print('warning: %s' % warning, file=sys.stderr)
    parts = tuple(bundle.layout.parts)
    return (evaluation.ModelJudge(bundle, args.threshold), args.solution or smallest_solution(parts), parts,
            'model %s' % os.path.basename(bundle.path), bundle.path)


def run(args):
    from sk_tracking.commands import CommandError
    if not args.labels:
        raise CommandError('--labels LABELS.csv is required (start_s,end_s,class rows)')
    if not os.path.exists(args.source):
        raise CommandError('%s: no such file or folder' % args.source)
    if not (args.fps > 0 and args.fps < float('inf')):
        raise CommandError('--fps must be a positive number of images per second, got %g' % args.fps)
    if args.max_tiles < 1:
        raise CommandError('--max-tiles must be at least 1, got %d' % args.max_tiles)
    judge, solution, parts, what, model_path = load_judge(args)
    try:
        spans = SpanLabels.from_csv(args.labels)
    except LabelsError as exc:
        raise CommandError(str(exc)) from None
    except OSError as exc:
        raise CommandError('%s: %s' % (args.labels, exc.strerror)) from None
    inputs = [('source', args.source), ('labels', args.labels)] + ([('model', model_path)] if model_path else [])
    json_path, sheet_path = output_paths(args, inputs)

    tiles = []

    def on_misread(outcome, seen):
        if sheet_path and len(tiles) < args.max_tiles:
            tiles.append(contact_sheet.misread_tile(outcome, seen))

    def detector(still=False):
        return LandmarkDetector(solution, parts, static_image_mode=still, mirrored=args.mirrored)
    try:
        if is_bag(args.source):
            frames = bag_frames(args.source, args.topic, detector)
            result = evaluation.evaluate_frames(frames, spans, judge, on_misread=on_misread)
            frames.close()
        else:
            source = open_source(args.source, realtime=False, roi=args.roi)
            still = source.still_images
            with source, detector(still) as mp:
                result = evaluation.evaluate_frames(
                    evaluation.media_frames(source, mp, args.fps if still else None), spans, judge,
                    on_misread=on_misread)
    except (SourceError, PerceptionError, LayoutError, ImageConversionError, bundles.BundleError) as exc:
        raise CommandError(str(exc)) from None
    if result.labelled == 0:
        raise CommandError('%s: no frame of %s lies inside a labelled span (%d frames read, labels %g-%g s)'
                           % (args.labels, args.source, result.frames_read, spans.spans[0].start_s, spans.end_s))
    summary = result.summary()
    summary.update(source=os.path.abspath(args.source), labels=os.path.abspath(args.labels), judged_by=what)
    try:
        if json_path:
            paths.atomic_write_text(json_path, json.dumps(summary, indent=1) + '\n')
        if sheet_path:
            paths.atomic_write_bytes(sheet_path, contact_sheet.png_bytes(contact_sheet.contact_sheet(tiles)))
    except paths.WriteError as exc:
        raise CommandError(str(exc), status=1) from None
    print('%s on %s' % (what, args.source))
    print(evaluation.format_report(summary))
    if json_path:
        print('figures: %s' % json_path)
    if sheet_path:
        shown = '' if len(tiles) == len(summary['misread']) else ' (the first %d of %d)' % (
            len(tiles), len(summary['misread']))
        print('misread frames: %s%s' % (sheet_path, shown))
    return 0
