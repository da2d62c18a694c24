"""RViz on a virtual screen: start Xvfb, grab the screen, tell what rviz/sk_tracking.rviz drew.

Shared by test/test_rviz.py, test/test_install_space.py and tools/rviz_picture.py (which
makes docs/rviz.png). RViz renders with Mesa's software OpenGL (softpipe, see
SOFTWARE_GL) under Xvfb, so no GPU or real display is needed.

What a screenshot shows is judged by colour, in the 3-D view (the largest area of the
view's background colour, 48;48;48 in the config) and beside it:

- the base's path: pixels of the Path display's colour (255;140;0, drawn unlit);
- the robot model: pixels of the Husky's yellow top plate (lit, so a hue, not one colour);
- the skeleton: pixels of the pose's bone colour (60;160;230, unlit lines);
- the annotated image: many distinct colours outside the 3-D view (the image panel);
- not blank: many distinct colours in all.
"""

import os
import select
import shutil
import subprocess
import time

import numpy as np

SCREEN = (1280, 800)
#: Mesa's software OpenGL, and its softpipe driver rather than llvmpipe: with llvmpipe
#: (Mesa 22.3, LLVM 15) about one RViz start in eight here died at once with SIGABRT
#: "free(): invalid next size (fast)" (gdb: inside LLVM's MCJIT teardown in swrast_dri.so)
#: or SIGSEGV, before any window; softpipe, which compiles no shaders, started 50 of 50.
SOFTWARE_GL = {'LIBGL_ALWAYS_SOFTWARE': '1', 'GALLIUM_DRIVER': 'softpipe'}
#: rviz/sk_tracking.rviz: the 3-D view's background and the Path display's colour.
BACKGROUND_RGB = (48, 48, 48)
PATH_RGB = (255, 140, 0)
#: The skeleton's bones: the pose's colour of the annotated image (perception.drawing), unlit lines.
SKELETON_RGB = (60, 160, 230)
#: Thresholds of a drawn view: pixel counts, on the 1280x800 screen of the config.
MIN_COLOURS = 1000
MIN_PATH_PX = 150
MIN_ROBOT_PX = 150
MIN_SKELETON_PX = 100
MIN_IMAGE_COLOURS = 3000


def available():
    """None when Xvfb and rviz are installed, else why the RViz tests cannot run."""
    missing = [name for name in ('Xvfb', 'rviz') if shutil.which(name) is None]
    return ('%s not installed (tools/apt-packages.txt; make setup installs them)' % ', '.join(missing)
            if missing else None)


class Xvfb:
    """A virtual X screen on a free display, for as long as the ``with`` block runs.

    Xvfb picks the display itself (``-displayfd``), so parallel runs never collide.
    """

    def __init__(self, size=SCREEN, timeout_s=60.0):
        self.size = size
        self.timeout_s = timeout_s
        self.proc = None
        self.display = None

    def __enter__(self):
        read_fd, write_fd = os.pipe()
        self.proc = subprocess.Popen(
            ['Xvfb', '-displayfd', str(write_fd), '-screen', '0', '%dx%dx24' % self.size, '-nolisten', 'tcp',
             '-noreset'],  # no server reset (and refused connections) each time the last client leaves
            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        os.close(write_fd)
        try:
            text = ''
            deadline = time.monotonic() + self.timeout_s
            while not text.endswith('\n'):
                left = deadline - time.monotonic()
                if left <= 0 or self.proc.poll() is not None:
                    raise RuntimeError('Xvfb gave no display within %.0f s (exit %s): %s'
                                       % (self.timeout_s, self.proc.poll(), self._stderr()))
                ready, _, _ = select.select([read_fd], [], [], left)
                if ready:
                    chunk = os.read(read_fd, 64).decode()
                    if not chunk:
                        raise RuntimeError('Xvfb closed its display pipe: %s' % self._stderr())
                    text += chunk
            self.display = ':' + text.strip()
        except BaseException:
            self._stop()
            raise
        finally:
            os.close(read_fd)
        return self

    def _stderr(self):
        if self.proc.poll() is None:
            return ''
        return self.proc.stderr.read()[-2000:]

    def env(self, base=None):
        """``base`` (default os.environ) with this display and Mesa's software renderer."""
        env = dict(os.environ if base is None else base)
        env.update(DISPLAY=self.display, **SOFTWARE_GL)
        # Importing the venv's opencv-python points Qt at its own bundled plugins; RViz
        # (Debian's Qt 5) then aborts loading that xcb plugin (seen in a full make test,
        # where earlier tests import cv2 in this process). Let RViz find its own.
        for name in ('QT_QPA_PLATFORM_PLUGIN_PATH', 'QT_PLUGIN_PATH'):
            env.pop(name, None)
        return env

    def grab(self):
        """The whole screen as an RGB uint8 array (height, width, 3)."""
        from PIL import ImageGrab
        return np.asarray(ImageGrab.grab(xdisplay=self.display).convert('RGB'))

    def _stop(self):
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()

    def __exit__(self, *exc):
        self._stop()
        self.proc.stderr.close()
        return False


def distinct_colours(rgb):
    flat = rgb.reshape(-1, 3).astype(np.uint32)
    return len(np.unique((flat[:, 0] << 16) | (flat[:, 1] << 8) | flat[:, 2]))


def view_box(rgb, background=BACKGROUND_RGB, share=0.3):
    """(top, bottom, left, right) of the 3-D view: the rows and columns mostly of its background.

    None when the background colour fills no area (RViz has not drawn yet).
    """
    mask = np.all(rgb == np.array(background, np.uint8), axis=2)
    rows = np.flatnonzero(mask.mean(axis=1) > share)
    cols = np.flatnonzero(mask.mean(axis=0) > share)
    if len(rows) < 50 or len(cols) < 50:
        return None
    return rows[0], rows[-1] + 1, cols[0], cols[-1] + 1


def robot_yellow(rgb):
    """Mask of the Husky's yellow plate under RViz's lights: red and green alike, blue low."""
    r, g, b = (rgb[..., i].astype(np.int32) for i in range(3))
    return (r > 70) & (g > 70) & (np.abs(r - g) < 0.25 * np.maximum(r, g)) & (b < 0.45 * np.minimum(r, g))


def near(rgb, colour, tolerance=12):
    """Mask of the pixels within ``tolerance`` of ``colour`` in every channel."""
    return np.all(np.abs(rgb.astype(np.int32) - np.array(colour)) <= tolerance, axis=2)


def findings(rgb):
    """What one screenshot shows (a dict of counts; see the module docstring)."""
    out = {'colours': distinct_colours(rgb), 'view': None, 'path_px': 0, 'robot_px': 0, 'skeleton_px': 0,
           'image_colours': 0}
    box = view_box(rgb)
    if box is None:
        return out
    top, bottom, left, right = box
    view = rgb[top:bottom, left:right]
    out['view'] = [int(v) for v in box]
    out['path_px'] = int(near(view, PATH_RGB).sum())
    out['robot_px'] = int(robot_yellow(view).sum())
    out['skeleton_px'] = int(near(view, SKELETON_RGB).sum())
    out['image_colours'] = distinct_colours(rgb[:, :left]) if left > 0 else 0
    return out


def drawn(found):
    """Whether ``findings`` show everything the config draws: the view, path, robot, skeleton and image."""
    return (found['view'] is not None and found['colours'] >= MIN_COLOURS and found['path_px'] >= MIN_PATH_PX
            and found['robot_px'] >= MIN_ROBOT_PX and found['skeleton_px'] >= MIN_SKELETON_PX
            and found['image_colours'] >= MIN_IMAGE_COLOURS)


def save_png(rgb, path):
    from PIL import Image
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    Image.fromarray(rgb).save(path, optimize=True)


# --- a demo run watched on the screen ------------------------------------------------------

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEMO_ROI = '350,0,650,500'  # tools/demo.sh's crop of the Sports2D video to the person


def free_port():
    import socket
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def train_demo_model(video, data_dir, env=None):
    """Records the demo's labelled frames of ``video`` and trains the model, as make demo does.

    Returns the bundle name (``demo``) in ``data_dir``/models.
    """
    import sys
    steps = [['record', '--source', video, '--roi', DEMO_ROI, '--solution', 'pose',
              '--labels', os.path.join(ROOT, 'config', 'demo_labels.csv'), '--project', 'demo',
              '--data-dir', data_dir],
             ['train', '--csv', os.path.join(data_dir, 'demo.csv'), '--data-dir', data_dir, '--no-progress']]
    for step in steps:
        out = subprocess.run([sys.executable, '-m', 'sk_tracking'] + step, capture_output=True, text=True,
                             timeout=600, env=env, stdin=subprocess.DEVNULL)
        assert out.returncode == 0, (step[0], out.stdout[-2000:], out.stderr[-2000:])
    return 'demo'


class Watch:
    """What a watched run showed: the last shot, the last with RViz on screen, the last that
    showed everything (each with its findings), how many shots, when the first full one came."""

    def __init__(self):
        self.last = self.last_found = None
        self.window = self.window_found = None
        self.drawn = self.drawn_found = None
        self.shots = 0
        self.first_drawn_s = None


def watch(screen, proc, deadline_s, until_end=False, period_s=0.5):
    """Grabs ``screen`` every ``period_s`` while ``proc`` runs.

    Stops at the first shot that shows everything (:func:`drawn`), or, with ``until_end``,
    runs on until ``proc`` ends and keeps the last such shot; in any case at ``deadline_s``
    wall-clock seconds. Returns a :class:`Watch`.
    """
    seen = Watch()
    start = time.monotonic()
    while proc.poll() is None and time.monotonic() - start < deadline_s:
        try:
            rgb = screen.grab()
        except OSError:  # the X server is busy or going: try again
            time.sleep(period_s)
            continue
        seen.shots += 1
        seen.last, seen.last_found = rgb, findings(rgb)
        if seen.last_found['view'] is not None:
            seen.window, seen.window_found = rgb, seen.last_found
        if drawn(seen.last_found):
            seen.drawn, seen.drawn_found = rgb, seen.last_found
            if seen.first_drawn_s is None:
                seen.first_drawn_s = time.monotonic() - start
            if not until_end:
                break
        time.sleep(period_s)
    return seen


def start_launch(command, env, log_path):
    """Starts ``command`` (``roslaunch ...``, or a shell that execs it) in a session of its own,
    so that :func:`stop` can end all of it; its output goes to ``log_path``."""
    log = open(log_path, 'w')
    try:
        return subprocess.Popen(list(command), env=env, stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)
    finally:
        log.close()


def stop(proc, timeout_s=60.0):
    """Ends a roslaunch from :func:`start_launch` as Ctrl-C does (SIGINT) and waits for it.

    Returns its exit code. Should it hang, its whole session is killed and AssertionError raised.
    """
    import signal
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise AssertionError('roslaunch did not end within %.0f s of SIGINT' % timeout_s) from None


def tail(path, n=3000):
    with open(path, errors='replace') as f:
        return f.read()[-n:]
