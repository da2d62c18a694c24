"""What happened in a run of the main job: frames, gestures, and where the base went.

:class:`RunLog` collects timestamped events from the demo monitor node (frames seen,
gestures published, odometry poses) and turns them into a summary a newcomer can read,
and a PNG of the base's path with the gestures along it. Plain Python and matplotlib
(Agg): no ROS.
"""

import collections
import math
import os

import numpy as np

from sk_tracking.core import paths


def unwrap_angles(angles_rad):
    """Removes the 2*pi jumps of a yaw sequence so that a full turn reads as 2*pi."""
    return [float(a) for a in np.unwrap(np.asarray(angles_rad, dtype=float))]


def yaw_from_quaternion(x, y, z, w):
    """Yaw (rotation about z) in radians of a unit quaternion."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def model_figures(train_report=None, held_back=None):
    """How the run's model did before the run: on its training split and on held-back frames.

    Args:
        train_report: the ``train --report-json`` document (dict), or None.
        held_back: the ``evaluate --json`` document of a model trained the same way on
            all but the frames held back (``record --hold-back``), on those frames; or None.

    Returns:
        dict (empty when both are None): ``training_accuracy`` (the chosen algorithm's,
        on the random split of the training frames), ``training_test_frames``, and
        ``held_back_accuracy`` (per frame, None when no frame had a person),
        ``held_back_frames`` (frames with a person), ``held_back_right``,
        ``held_back_nobody`` (frames without one: not scored).
    """
    out = {}
    if train_report:
        out['training_accuracy'] = float(train_report['algorithms'][train_report['chosen']]['accuracy'])
        out['training_test_frames'] = int(train_report['n_test'])
    if held_back:
        out['held_back_accuracy'] = held_back['accuracy']
        out['held_back_frames'] = int(held_back['scored'])
        out['held_back_right'] = int(held_back['right'])
        out['held_back_nobody'] = int(held_back['nobody'])
    return out


def model_lines(figures):
    """The summary's lines for :func:`model_figures` ([] without figures)."""
    lines = []
    if 'training_accuracy' in figures:
        lines.append('model: accuracy %.3f on %d test frames split at random from its recording '
                     '(near-duplicates of its training frames)' % (figures['training_accuracy'], figures['training_test_frames']))
    if 'held_back_accuracy' in figures:
        accuracy = figures['held_back_accuracy']
        lines.append('model: trained the same way without the last part of each class\'s time, accuracy %s '
                     'on those %d held-back frames it never saw (%d right; %d without a person, not scored)'
                     % ('-' if accuracy is None else '%.3f' % accuracy, figures['held_back_frames'],
                        figures['held_back_right'], figures['held_back_nobody']))
    return lines


class RunLog:
    """Accumulates one run's events. Times are seconds on any common clock.

    Args:
        plan: sk_tracking.control.planned_path.PlannedSegment list, or None.
        model: :func:`model_figures` of the run's model, or None.
    """

    def __init__(self, plan=None, model=None):
        self.frames = []          # (t, person_seen)
        self.gestures = []        # (t, name, action, probability)
        self.poses = []           # (t, x, y, yaw)
        #: planned_path.PlannedSegment list, times from the first frame; None without one.
        self.plan = plan
        self.model = dict(model or {})

    def add_frame(self, t, person_seen):
        self.frames.append((float(t), bool(person_seen)))

    def add_gesture(self, t, name, action, probability):
        self.gestures.append((float(t), str(name), str(action), float(probability)))

    def add_pose(self, t, x, y, yaw):
        self.poses.append((float(t), float(x), float(y), float(yaw)))

    def action_at(self, t):
        """The action of the newest gesture at or before ``t`` ("" before the first)."""
        action = ''
        for tg, _, a, _ in self.gestures:
            if tg > t:
                break
            action = a
        return action

    def _pose_at(self, t):
        """The newest pose at or before ``t`` (the first pose before any)."""
        best = self.poses[0]
        for pose in self.poses:
            if pose[0] > t:
                break
            best = pose
        return best

    def driven_segments(self):
        """Per planned segment: what the base really did over the segment's time span.

        Returns:
            A list of dicts (name, action, planned and driven distance_m and heading_deg),
            [] without a plan, frames or poses.
        """
        if not self.plan or not self.frames or not self.poses:
            return []
        t0 = self.frames[0][0]
        yaws = unwrap_angles([p[3] for p in self.poses])
        unwrapped = {id(p): y for p, y in zip(self.poses, yaws)}
        out = []
        for seg in self.plan:
            ta, tb = t0 + seg.start_s, t0 + seg.end_s
            inside = [p for p in self.poses if ta < p[0] < tb]
            path = [self._pose_at(ta)] + inside + [self._pose_at(tb)]
            distance = sum(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(path, path[1:]))
            heading = math.degrees(unwrapped[id(path[-1])] - unwrapped[id(path[0])])
            out.append({'name': seg.name, 'class': seg.label, 'action': seg.action,
                        'start_s': round(seg.start_s, 3), 'end_s': round(seg.end_s, 3),
                        'planned_distance_m': round(seg.distance_m, 3),
                        'planned_heading_deg': round(seg.heading_deg, 1),
                        'distance_m': round(distance, 3), 'heading_deg': round(heading, 1)})
        return out

    def summary(self):
        """A dict of the run's figures (see the keys); safe to dump as JSON."""
        frames = len(self.frames)
        duration_s = (self.frames[-1][0] - self.frames[0][0]) if frames > 1 else 0.0
        names = collections.Counter(n for _, n, _, _ in self.gestures if n)
        # An action "episode" is a run of consecutive gestures with the same action.
        episodes = collections.Counter()
        last = None
        for _, _, action, _ in self.gestures:
            if action != last and action:
                episodes[action] += 1
            last = action
        distance = 0.0
        for (_, x0, y0, _), (_, x1, y1, _) in zip(self.poses, self.poses[1:]):
            distance += math.hypot(x1 - x0, y1 - y0)
        if self.poses:
            (_, xs, ys, _), (_, xe, ye, _) = self.poses[0], self.poses[-1]
            yaws = unwrap_angles([p[3] for p in self.poses])
            heading_deg = math.degrees(yaws[-1] - yaws[0])
        else:
            xs = ys = xe = ye = 0.0
            heading_deg = 0.0
        out = {
            'frames': frames,
            'frames_with_person': sum(1 for _, seen in self.frames if seen),
            'duration_s': round(duration_s, 2),
            'frames_per_s': round((frames - 1) / duration_s, 1) if duration_s > 0 else 0.0,
            'gesture_messages': len(self.gestures),
            'gestures_seen': dict(names),
            'action_episodes': dict(episodes),
            'distance_m': round(distance, 3),
            'displacement_m': [round(xe - xs, 3), round(ye - ys, 3)],
            'heading_change_deg': round(heading_deg, 1),
            'end_pose': [round(xe, 3), round(ye, 3)],
            'segments': self.driven_segments(),
        }
        out.update(self.model)
        return out

    def summary_text(self, extra_lines=()):
        """The summary as a few lines of plain text."""
        s = self.summary()
        gestures = ', '.join('%s x%d' % kv for kv in sorted(s['gestures_seen'].items())) or 'none'
        episodes = ', '.join('%s %d time(s)' % kv for kv in sorted(s['action_episodes'].items())) or 'none'
        lines = [
            'frames: %d in %.1f s (%.1f frames/s), a person in %d of them'
            % (s['frames'], s['duration_s'], s['frames_per_s'], s['frames_with_person']),
            'gestures recognised (per frame): %s' % gestures,
            'robot actions started: %s' % episodes,
            'base moved %.2f m along its path, ended %.2f m ahead and %.2f m to the left of its start, '
            'heading changed %+.0f deg (positive = counter-clockwise)'
            % (s['distance_m'], s['displacement_m'][0], s['displacement_m'][1], s['heading_change_deg']),
        ]
        if s['segments']:
            lines.append('planned (every segment drives its action for its whole length) vs driven:')
            lines.append('  %-16s %-6s %8s %8s   %9s %9s' % ('segment', 'action', 'plan m', 'drove m',
                                                          'plan deg', 'drove deg'))
            for seg in s['segments']:
                lines.append('  %-16s %-6s %8.2f %8.2f   %+9.0f %+9.0f'
                             % (seg['name'][:16], seg['action'] or '-', seg['planned_distance_m'],
                                seg['distance_m'], seg['planned_heading_deg'], seg['heading_deg']))
            planned_m = sum(seg['planned_distance_m'] for seg in s['segments'])
            planned_deg = sum(seg['planned_heading_deg'] for seg in s['segments'])
            lines.append('  %-16s %-6s %8.2f %8.2f   %+9.0f %+9.0f' % ('total', '', planned_m, s['distance_m'],
                                                                   planned_deg, s['heading_change_deg']))
        return '\n'.join(list(extra_lines) + lines + model_lines(self.model))

    def planned_polyline(self):
        """[(x, y)] of the planned path (from the plan's segment end poses), starting at (0, 0)."""
        points = [(0.0, 0.0)]
        for seg in self.plan or ():
            points.append(seg.end_pose[:2])
        return points

    def plot_path(self, path_png, title='Base path'):
        """Writes the base's x-y path, coloured by the action in force, to ``path_png``."""
        import matplotlib
        from matplotlib.figure import Figure
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        del matplotlib
        colours = {'GO': 'tab:green', 'BACK': 'tab:purple', 'LEFT': 'tab:blue', 'RIGHT': 'tab:orange',
                   'STOP': 'tab:red', '': 'tab:gray'}
        fig = Figure(figsize=(6.4, 7.2), dpi=100)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(2, 1, 1)
        if self.plan:
            xs, ys = zip(*self.planned_polyline())
            ax.plot(xs, ys, '--', color='black', lw=1.5, alpha=0.6, label='planned')
            ax.plot(xs[1:], ys[1:], 'k.', ms=5)
        if self.poses:
            segments = []
            for (t0, x0, y0, _), (t1, x1, y1, _) in zip(self.poses, self.poses[1:]):
                segments.append((self.action_at(t0), (x0, x1), (y0, y1)))
            seen = set()
            for action, xs, ys in segments:
                label = (action or 'none') if action not in seen else None
                seen.add(action)
                ax.plot(xs, ys, '-', color=colours.get(action, 'black'), lw=3, label=label)
            ax.plot(self.poses[0][1], self.poses[0][2], 'ko', ms=8, label='start')
            ax.plot(self.poses[-1][1], self.poses[-1][2], 'k^', ms=9, label='end')
            # Mark where each new action began.
            last = None
            for t, _, action, _ in self.gestures:
                if action and action != last:
                    pose = min(self.poses, key=lambda p: abs(p[0] - t))
                    ax.annotate(action, (pose[1], pose[2]), textcoords='offset points', xytext=(4, 6),
                                fontsize=8, color=colours.get(action, 'black'))
                last = action
            ax.legend(loc='best', fontsize=8)
        ax.set_xlabel('x (m, odom)')
        ax.set_ylabel('y (m, odom)')
        ax.set_title(title)
        ax.set_aspect('equal', adjustable='datalim')
        ax.grid(True, alpha=0.3)
        self._plot_timeline(fig.add_subplot(2, 1, 2), colours)
        fig.tight_layout()
        paths.atomic_write_figure(path_png, fig)

    def _plot_timeline(self, ax, colours):
        """Action in force over time (bands) and the base's forward speed (line)."""
        t0 = min([p[0] for p in self.poses] + [g[0] for g in self.gestures] + [0.0 if not
                 (self.poses or self.gestures) else float('inf')])
        for (ta, _, action, _), nxt in zip(self.gestures, self.gestures[1:] + [None]):
            tb = nxt[0] if nxt is not None else ta + 0.05
            if action:
                ax.axvspan(ta - t0, tb - t0, color=colours.get(action, 'black'), alpha=0.25, lw=0)
        speeds = []
        for (ta, xa, ya, _), (tb, xb, yb, _) in zip(self.poses, self.poses[1:]):
            if tb > ta:
                speeds.append(((ta + tb) / 2 - t0, math.hypot(xb - xa, yb - ya) / (tb - ta)))
        if speeds:
            ax.plot([s[0] for s in speeds], [s[1] for s in speeds], 'k-', lw=1, label='base speed')
            ax.legend(loc='upper left', fontsize=8)
            heading = ax.twinx()
            yaws = unwrap_angles([p[3] for p in self.poses])
            heading.plot([p[0] - t0 for p in self.poses], [math.degrees(y - yaws[0]) for y in yaws],
                         '--', color='tab:blue', lw=1, label='heading change')
            heading.set_ylabel('heading change (deg, CCW +)')
            heading.legend(loc='upper right', fontsize=8)
        ax.set_xlabel('time (s); bands: action in force (colours as above)')
        ax.set_ylabel('speed (m/s)')
        ax.grid(True, alpha=0.3)

    def events(self):
        """Every recorded event (frames, gestures, poses) as a JSON-able dict, to compare runs."""
        return {'frames': self.frames, 'gestures': self.gestures, 'poses': self.poses}

    def write(self, out_dir, extra_lines=()):
        """Writes summary.json, summary.txt, run_log.json (events) and path.png into ``out_dir``.

        Returns:
            The summary text.
        """
        text = self.summary_text(extra_lines)
        paths.atomic_write_json(os.path.join(out_dir, 'run_log.json'), self.events())
        paths.atomic_write_json(os.path.join(out_dir, 'summary.json'), self.summary(), indent=2, sort_keys=True)
        paths.atomic_write_text(os.path.join(out_dir, 'summary.txt'), text + '\n')
        self.plot_path(os.path.join(out_dir, 'path.png'))
        return text
