"""``landmarks PATH``: MediaPipe landmarks of every image or video frame, as JSON lines."""

import json
import os
import sys

from sk_tracking.perception.landmark_detector import SOLUTION_PARTS, SOLUTIONS, LandmarkDetector, PerceptionError
from sk_tracking.perception.layout import LayoutError, parse_parts
from sk_tracking.perception.source_registry import open_source
from sk_tracking.perception.sources import SourceError


def register(subparsers):
    p = subparsers.add_parser('landmarks', help='print the landmarks found in an image, folder or video',
                              description='Runs MediaPipe on every image or video frame and prints one '
                                          'JSON object per frame: frame, width, height, present, H_Key.')
    p.add_argument('path', help='an image, a folder of images, or a video file')
    p.add_argument('--solution', choices=SOLUTIONS, default='holistic')
    p.add_argument('--parts', default=None,
                   help='comma list of parts (default: every part of the solution but face)')
    p.add_argument('--json', action='store_true', help='one JSON object per frame (the only output format)')
    p.add_argument('--max-frames', type=int, default=None, help='stop after this many frames')
    p.add_argument('--mirrored', action='store_true', help='the input is a mirrored selfie view')
    p.set_defaults(func=run)


def default_parts(solution):
    return tuple(p for p in SOLUTION_PARTS[solution] if p != 'face')


def frame_record(index, detection, layout):
    """The JSON object printed for one frame."""
    h_key, present = layout.pack(detection.landmarks)
    return {
        'frame': index,
        'width': detection.width,
        'height': detection.height,
        'present': dict(zip(layout.parts, present)),
        'H_Key': [round(v, 6) for v in h_key.tolist()],
    }


def run(args):
    from sk_tracking.commands import CommandError
    if not os.path.exists(args.path):
        raise CommandError('%s: no such file or folder' % args.path)
    try:
        parts = parse_parts(args.parts) if args.parts else default_parts(args.solution)
        source = open_source(args.path)
    except (LayoutError, SourceError) as exc:
        raise CommandError(str(exc)) from None
    still_images = source.still_images
    try:
        with source, LandmarkDetector(args.solution, parts, static_image_mode=still_images,
                                      mirrored=args.mirrored) as detector:
            for frame in source:
                if args.max_frames is not None and frame.index >= args.max_frames:
                    break
                record = frame_record(frame.index, detector.process(frame.image), detector.layout)
                sys.stdout.write(json.dumps(record) + '\n')
    except (PerceptionError, SourceError) as exc:
        raise CommandError(str(exc)) from None
    return 0
