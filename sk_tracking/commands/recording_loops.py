"""The two loops of ``record``: a source's frames through MediaPipe, and a bag's Holistic messages.

:func:`record_frames` labels each frame of a video, camera or folder (by a
``SpanLabels`` or a ``RecordingSchedule``) and runs MediaPipe only on the frames that
get a label; :func:`record_bag` writes the messages of a bag with their own class or
relabelled by spans. Both write through a ``DatasetWriter``; the command
(:mod:`sk_tracking.commands.record`) checks everything before and reports after.
"""

import os
from typing import Any, Dict, Iterable, Iterator, Optional, Sequence, Tuple, Union

from sk_tracking.commands import bags
from sk_tracking.data.dataset_writer import DatasetWriter
from sk_tracking.data.recording_schedule import RecordingSchedule
from sk_tracking.data.span_labels import SpanLabels
from sk_tracking.perception.layout import Layout, LayoutError


def record_frames(source: Iterable[Any], detector: Any, writer: DatasetWriter,
                  labeller: Union[SpanLabels, RecordingSchedule], live: bool = False,
                  max_frames: Optional[int] = None) -> int:
    """Runs MediaPipe on the frames that get a label and writes them.

    Args:
        source: a sources.FrameSource.
        detector: a perception.LandmarkDetector (anything with ``process`` and ``layout``).
        writer: a dataset_writer.DatasetWriter of ``detector.layout``.
        labeller: a SpanLabels (video time) or a RecordingSchedule (frame time).
        live: take a frame's wall-clock stamp as its time (cameras), not its video time.
        max_frames: stop after this many frames.

    Returns:
        the number of frames read.
    """
    frames = 0
    for frame in source:
        if max_frames is not None and frames >= max_frames:
            break
        frames += 1
        t_s = frame.stamp_s if live else frame.source_time_s
        if isinstance(labeller, RecordingSchedule):
            if labeller.recording_at(t_s):
                # Look first: a frame in which nobody was found must not count as a sample.
                h_key, present = detector.layout.pack(detector.process(frame.image).landmarks)
                label = labeller.label(t_s, usable=not detector.layout.frame_problems(h_key, present))
                writer.write(label, h_key.tolist() if label else (), present if label else None)
                if labeller.done:
                    break
                continue
            label = labeller.label(t_s)
        else:
            if t_s >= labeller.end_s:
                break  # nothing labelled after the last span
            label = labeller.label_at(t_s)
        if not label:
            writer.write('', ())  # counted as unlabelled; no need to run MediaPipe
        else:
            h_key, present = detector.layout.pack(detector.process(frame.image).landmarks)
            writer.write(label, h_key.tolist(), present)
        if isinstance(labeller, RecordingSchedule) and labeller.done:
            break
    return frames


def bag_messages(path: str, topic: Optional[str] = None) -> Iterator[Tuple[float, Any]]:
    """Yields (t_s, msg) of the Holistic messages in a bag (:func:`sk_tracking.commands.bags.read_bag`).

    Raises:
        CommandError: when the bag cannot be read, or the topic is absent or ambiguous.
    """
    for _, t_s, msg in bags.read_bag(path, topic, ((bags.HOLISTIC_TYPE,),)):
        yield t_s, msg


def record_bag(path: str, csv_path: str, required_parts: Sequence[str], spans: Optional[SpanLabels] = None,
               topic: Optional[str] = None, max_frames: Optional[int] = None,
               json_path: Optional[str] = None) -> Tuple[Optional[DatasetWriter], int, int]:
    """Writes the labelled messages of a bag (relabelled by ``spans`` when given).

    ``csv_path`` and ``json_path`` are the checked project files (``projects.project_paths``).

    Returns:
        (writer or None when nothing was labelled, messages read, malformed messages).
    """
    writer: Optional[DatasetWriter] = None
    layouts: Dict[Tuple[str, ...], Layout] = {}
    messages = malformed = 0
    t0 = None
    for t_s, msg in bag_messages(path, topic):
        if max_frames is not None and messages >= max_frames:
            break
        messages += 1
        t0 = t_s if t0 is None else t0
        try:
            parts = tuple(msg.parts)
            layout = layouts.get(parts) or layouts.setdefault(parts, Layout(parts))
            layout.unpack(msg.H_Key, list(msg.present))  # the listener's checks: length, NaN, flags
        except LayoutError:
            malformed += 1
            continue
        label = spans.label_at(t_s - t0) if spans is not None else msg.Name
        if writer is None:
            if not label:
                continue
            writer = DatasetWriter(csv_path, layout, os.path.basename(path), required_parts, json_path=json_path)
        try:
            writer.write(label, msg.H_Key, msg.present, layout)
        except BaseException:
            writer.discard_if_empty()  # a failed recording leaves no header-only project
            raise
    return writer, messages, malformed
