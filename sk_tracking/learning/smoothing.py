"""N-frame smoothing: a class is reported once it held for N frames in a row."""


class Smoother:
    """Reports a class only after it was accepted for ``frames`` consecutive frames.

    Args:
        frames: consecutive frames needed (1 reports every accepted frame).

    Raises:
        ValueError: ``frames`` is not a whole number >= 1.
    """

    def __init__(self, frames: int = 1):
        if int(frames) != frames or frames < 1:
            raise ValueError('smoothing frames must be a whole number >= 1, got %r' % (frames,))
        self.frames = int(frames)
        self._name = ''
        self._count = 0

    @property
    def count(self) -> int:
        """Consecutive frames the current class has been accepted."""
        return self._count

    def reset(self) -> None:
        """Forgets the current class and its count."""
        self._name, self._count = '', 0

    def update(self, name: str) -> str:
        """Feeds one frame's accepted class ('' for none) and returns the stable class or ''."""
        if not name:
            self.reset()
            return ''
        if name == self._name:
            self._count += 1
        else:
            self._name, self._count = name, 1
        return name if self._count >= self.frames else ''
