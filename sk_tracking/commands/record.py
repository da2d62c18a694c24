"""``record``: write a labelled landmark dataset offline, from a video, a camera or a bag.

Labels come from one of:

- ``--labels LABELS.csv`` (``start_s,end_s,class`` rows): frames inside a span get its
  class, the others are not written; video time for videos, message time since the
  bag's first message for bags;
- ``--classes A,B --samples-per-class N --countdown S``: the class-by-class schedule of
  ``sk_tracking.data.recording_schedule`` (for a camera: a person takes each position in turn);
- for a bag without either: the class each message already carries (``Name``).

``--interactive`` asks the original project's questions (project name, positions)
instead; it is never the default. Several runs append to one project; the metadata
records which rows came from which source.

The project files must resolve (symlinks followed) inside ``--data-dir``;
``--allow-outside`` accepts a ``PROJECT.csv`` or ``.json`` that is a symlink to elsewhere.

The loops that read the frames or messages and write the rows are
:mod:`sk_tracking.commands.recording_loops`; this module is the command: its options,
the checks before anything is read, and what it says at the end.
"""

import json
import os
import sys

from sk_tracking.commands.recording_loops import record_bag, record_frames
from sk_tracking.core import paths
from sk_tracking.core.params import ParameterError
from sk_tracking.data import dataset_writer
from sk_tracking.data import project as projects
from sk_tracking.data.interactive_prompts import ask_interactively
from sk_tracking.data.recording_schedule import SCHEDULE_PARAMETERS, RecordingSchedule, parse_classes
from sk_tracking.data.span_labels import LabelsError, SpanLabels
from sk_tracking.perception.landmark_detector import SOLUTION_PARTS, SOLUTIONS, LandmarkDetector, PerceptionError
from sk_tracking.perception.layout import LayoutError, parse_parts
from sk_tracking.perception.source_registry import open_source
from sk_tracking.perception.sources import SourceError
from sk_tracking.perception.video_source import open_video_file



def register(subparsers):
    p = subparsers.add_parser('record', help='write a labelled landmark CSV from a video, camera or bag',
                              description=__doc__.split('\n\n', 1)[1],
                              formatter_class=__import__('argparse').RawDescriptionHelpFormatter)
    p.add_argument('--source', required=True,
                   help='a video file, a camera index or device, an image folder, or a .bag of Holistic messages')
    p.add_argument('--project', help='project name: writes DATA_DIR/PROJECT.csv and .json')
    p.add_argument('--data-dir', default=projects.DEFAULT_DATA_DIR, help='default: %(default)s')
    p.add_argument('--allow-outside', action='store_true',
                   help='write project files that resolve (through a symlink) outside the data directory')
    p.add_argument('--labels', help='LABELS.csv of start_s,end_s,class rows')
    p.add_argument('--hold-back', type=float, default=None, metavar='FRACTION',
                   help='with --labels: record all but the last FRACTION of each class\'s labelled time, '
                        'and write those held-back spans to --held-back-labels (for evaluate --model)')
    p.add_argument('--held-back-labels', metavar='FILE',
                   help='where --hold-back writes the held-back spans (a LABELS.csv; relative to DATA_DIR)')
    p.add_argument('--classes', help='comma list of classes to record in turn (schedule mode)')
    p.add_argument('--samples-per-class', type=int, default=SCHEDULE_PARAMETERS.default('samples_per_class'),
                   help='schedule mode (default %(default)s)')
    p.add_argument('--countdown', type=float, default=SCHEDULE_PARAMETERS.default('countdown'),
                   help='schedule mode, seconds (default %(default)s)')
    p.add_argument('--interactive', action='store_true',
                   help="ask for the project and positions at the terminal (the original project's prompts)")
    p.add_argument('--solution', choices=SOLUTIONS, default='holistic', help='videos and cameras')
    p.add_argument('--parts', help='comma list of parts (default: every part of the solution but face)')
    p.add_argument('--required-parts', default='',
                   help='frames missing one of these parts are skipped (without it, frames in which no '
                        'part was found are; frames with a degenerate part always are)')
    p.add_argument('--topic', help='bag topic (default: the only sk_tracking/Holistic topic)')
    p.add_argument('--mirrored', action='store_true', help='the input is a mirrored selfie view')
    p.add_argument('--roi', default='', help='videos and cameras: crop x,y,w,h in pixels before MediaPipe')
    p.add_argument('--max-frames', type=int, help='stop after this many frames or messages')
    p.add_argument('--json', action='store_true', help='print the summary as JSON')
    p.set_defaults(func=run)


def is_bag(path):
    return str(path).lower().endswith('.bag') and os.path.isfile(path)


def announced_frames(path):
    """The frame count a video file's container announces, or None (cameras, folders, unknown)."""
    import cv2
    if not os.path.isfile(str(path)):
        return None
    try:
        cap = open_video_file(str(path))  # a regular file only: never blocks on a FIFO
    except SourceError:
        return None
    try:
        count = cap.get(cv2.CAP_PROP_FRAME_COUNT) if cap.isOpened() else 0
    finally:
        cap.release()
    return int(count) if count and count > 0 else None


def end_warnings(spans, frames_read, fps, announced=None):
    """Warnings for a video that ended before its labels did.

    Args:
        spans: the SpanLabels the frames were labelled with.
        frames_read: frames the source delivered before it ended.
        fps: its frame rate.
        announced: the frame count its container announces, when known.

    Returns:
        list of warning lines: one per span reaching past the last frame, and one when
        the file delivered fewer frames than it announces (truncated or damaged).
    """
    end_s = frames_read / fps
    out = []
    if announced is not None and frames_read < announced - 1:  # containers round by one frame
        out.append('the video announces %d frames (%.2f s) but ended after %d (%.2f s): the file is '
                   'truncated or damaged' % (announced, announced / fps, frames_read, end_s))
    for span in spans.spans:
        if span.start_s >= end_s:
            out.append('span %g-%g s (%s) starts after the video ends at %.2f s: no frame labelled'
                       % (span.start_s, span.end_s, span.label, end_s))
        elif span.end_s > end_s:
            out.append('span %g-%g s (%s) runs past the video\'s end at %.2f s: only %g-%.2f s labelled'
                       % (span.start_s, span.end_s, span.label, end_s, span.start_s, end_s))
    return out


def nothing_written(writer, n_read, unit):
    """Why a session wrote no row, from the writer's skip counts."""
    skipped = dict(writer.skipped)
    if set(skipped) <= {dataset_writer.SKIP_UNLABELLED}:
        return 'none of the %d %s read lies inside a labelled span' % (n_read, unit)
    return 'every labelled one of the %d %s read was skipped (%s)' % (
        n_read, unit, ', '.join('%s %d' % kv for kv in sorted(skipped.items())))


def warn_repaired(writer):
    """Says on stderr what the writer cut from a torn project file, if anything."""
    if writer.repaired:
        print('warning: %s' % writer.repaired, file=sys.stderr)


def print_summary(summary, as_json):
    if as_json:
        print(json.dumps(summary, indent=1))
        return
    print('%s: %d rows written from %s (%d %s read)' % (summary['csv'], summary['rows_written'],
                                                       summary['source'], summary['frames_read'],
                                                       summary['unit']))
    width = max([len(c) for c in summary['project_classes']] + [5])
    print('  %-*s  %8s  %8s' % (width, 'class', 'this run', 'project'))
    for name, total in summary['project_classes'].items():
        print('  %-*s  %8d  %8d' % (width, name, summary['classes'].get(name, 0), total))
    if summary['skipped']:
        print('  skipped: ' + ', '.join('%s %d' % kv for kv in summary['skipped'].items()))
    nobody = sum(n for reason, n in summary['skipped'].items()
                 if reason == dataset_writer.SKIP_NOBODY or reason.startswith(('degenerate ', 'missing ')))
    if summary.get('held_back_labels'):
        print('  held back from this recording (evaluate a model on them): %s' % summary['held_back_labels'])
    if nobody:
        print('  %d labelled frame%s without the person (nobody found, a part missing or degenerate) '
              'not recorded: "nobody" is never a class' % (nobody, '' if nobody == 1 else 's'))


def held_back_labels_path(args):
    """The checked path of ``--held-back-labels``: inside the data directory, not the labels read."""
    from sk_tracking.commands import CommandError
    path = paths.writable_path(args.held_back_labels, projects.expand_data_dir(args.data_dir), args.allow_outside,
                               what='held-back labels')
    if path == os.path.realpath(args.labels):
        raise CommandError('--held-back-labels %s would overwrite the --labels file' % path)
    return path


def run(args):
    from sk_tracking.commands import CommandError
    project, classes = args.project, args.classes
    if args.interactive:
        if not sys.stdin.isatty():
            raise CommandError('--interactive needs a terminal; give --project and --classes or --labels')
        project, asked = ask_interactively()
        classes = classes or ','.join(asked)
    if not project:
        raise CommandError('--project is required (or --interactive)')
    if args.labels and classes:
        raise CommandError('give --labels or --classes, not both')
    try:
        csv_path, json_path = projects.project_paths(args.data_dir, project, args.allow_outside)
        # The project is appended to (its own files); it is never the labels file or the source read.
        projects.check_outputs([('project file', csv_path), ('project metadata', json_path)], args.data_dir,
                               inputs=[args.labels, args.source if os.path.isfile(str(args.source)) else None],
                               own=[csv_path, json_path])
        required = parse_parts(args.required_parts) if args.required_parts else ()
        spans = SpanLabels.from_csv(args.labels) if args.labels else None
        held_back = held_back_path = None
        if args.hold_back is not None or args.held_back_labels:
            if spans is None or args.hold_back is None or not args.held_back_labels:
                raise CommandError('--hold-back FRACTION and --held-back-labels FILE go together, with --labels')
            spans, held_back = spans.hold_back(args.hold_back)
            held_back_path = held_back_labels_path(args)
        schedule = None
        if classes:
            schedule = RecordingSchedule(parse_classes(classes), args.samples_per_class, args.countdown,
                                         log=lambda text: print(text, file=sys.stderr))
    except (projects.DatasetError, LayoutError, LabelsError, ParameterError, paths.PathError) as exc:
        raise CommandError(str(exc)) from None
    except OSError as exc:
        raise CommandError('%s: %s' % (exc.filename, exc.strerror)) from None
    writer = None
    try:
        if is_bag(args.source):
            if schedule is not None:
                raise CommandError('a bag is labelled by its messages or by --labels, not --classes')
            writer, n_read, malformed = record_bag(args.source, csv_path, required, spans, args.topic,
                                                   args.max_frames, json_path)
            if writer is None:
                raise CommandError('%s: no labelled message among %d (give --labels to label them); '
                                   'nothing written' % (args.source, n_read))
            warn_repaired(writer)
            unit = 'messages'
            if malformed:
                writer.skipped['malformed'] += malformed
        else:
            if spans is None and schedule is None:
                raise CommandError('a video or camera needs --labels or --classes (or --interactive)')
            parts = parse_parts(args.parts) if args.parts else tuple(
                p for p in SOLUTION_PARTS[args.solution] if p != 'face')
            source = open_source(args.source, realtime=False, roi=args.roi)
            live = source.live  # read with realtime off: only a camera runs on its own clock
            with source, LandmarkDetector(args.solution, parts, mirrored=args.mirrored) as detector:
                writer = dataset_writer.DatasetWriter(csv_path, detector.layout, os.path.basename(str(args.source)),
                                               required, json_path=json_path)
                warn_repaired(writer)
                n_read = record_frames(source, detector, writer, spans or schedule, live, args.max_frames)
            fps = source.fps
            if spans is not None and fps and not live and n_read / fps < spans.end_s and \
                    (args.max_frames is None or n_read < args.max_frames):
                for line in end_warnings(spans, n_read, fps, announced_frames(args.source)):
                    print('warning: %s' % line, file=sys.stderr)
            unit = 'frames'
        if writer.rows_written == 0:
            raise CommandError('%s: %s; nothing written' % (args.source, nothing_written(writer, n_read, unit)))
        writer.close()
        if held_back is not None:
            paths.atomic_write_text(held_back_path, held_back.to_csv_text())
    except BaseException as exc:
        if writer is not None:
            writer.discard_if_empty()  # a failed recording leaves no header-only project behind
        if isinstance(exc, (projects.WriteFailedError, paths.WriteError)):
            raise CommandError(str(exc), status=1) from None
        if isinstance(exc, (projects.DatasetError, LayoutError, SourceError, PerceptionError)):
            raise CommandError(str(exc)) from None
        raise
    summary = writer.summary()
    summary.update(frames_read=n_read, unit=unit, project_classes=writer.metadata()['classes'])
    if held_back is not None:
        summary['held_back_labels'] = held_back_path
    print_summary(summary, args.json)
    return 0
