"""Opening input files safely: regular files only, read whole within a size bound.

Every reader of data, models, configs and media opens its files through here, because
a path can name something that is not a file:

- a FIFO (named pipe): ``open`` blocks until a writer appears, in a system call that
  Python restarts after SIGINT, so Ctrl-C does nothing;
- a device: ``/dev/zero`` (or a symlink to it) reads forever and exhausts memory; opening
  some devices (a tape, a serial port) acts on them;
- a socket: cannot be opened at all, with a confusing error.

:func:`open_regular` refuses each by name before opening it (``os.stat`` follows the
symlinks to what the path resolves to), then opens with ``O_NONBLOCK`` and checks again
with ``fstat`` on the open descriptor, so a file swapped for a FIFO in between is still
refused and never blocks. :func:`read_bytes` and :func:`read_text` read a file whole,
refusing one larger than the caller's bound (from its size, before reading, and again
while reading, for a file that grows). :func:`loads_json` parses JSON whose nesting is
bounded, so a document nested 200,000 deep is one error instead of a RecursionError.

The errors are ``OSError`` subclasses with ``strerror`` set, so a reader's existing
``except OSError`` turns them into its own one-line error naming the file.
"""

import errno
import itertools
import json
import os
import re
import stat
from typing import Any, BinaryIO, Optional, Union

from sk_tracking.core.errors import DataError

#: What names a file here: a str path, or an os.PathLike such as pathlib.Path.
PathLike = Union[str, 'os.PathLike[str]']
#: Largest configuration file read (YAML: action maps, robot, arm, drone, performance).
MAX_CONFIG_BYTES = 1 << 20
#: Largest metadata file (``<project>.json``) or labels CSV read.
MAX_METADATA_BYTES = 16 << 20
#: Largest image file read (a 8K PNG is well under it).
MAX_IMAGE_BYTES = 256 << 20
#: Deepest nesting of arrays and objects in a JSON document read (metadata is 3-4 deep).
MAX_JSON_DEPTH = 64

_KINDS = ((stat.S_ISFIFO, 'a FIFO (named pipe)'), (stat.S_ISCHR, 'a character device'),
          (stat.S_ISBLK, 'a block device'), (stat.S_ISSOCK, 'a socket'))


class NotRegularFileError(OSError, DataError):
    """The path names a FIFO, a device or a socket (``strerror`` says which)."""


class FileTooLargeError(OSError, DataError):
    """The file is larger than its reader's bound (``strerror`` gives both sizes)."""


class JSONDepthError(DataError):
    """A JSON document nests arrays and objects deeper than allowed."""


def file_kind(mode: int) -> str:
    """What a ``st_mode`` that is not a regular file is ('a FIFO (named pipe)', ...)."""
    for test, kind in _KINDS:
        if test(mode):
            return kind
    return 'not a regular file'


def check_regular(path: PathLike, st: os.stat_result, max_bytes: Optional[int] = None) -> None:
    """Raises when ``st`` (the stat of ``path``) is not a regular file or is too large.

    Raises:
        IsADirectoryError: a folder.
        NotRegularFileError: a FIFO, a device or a socket.
        FileTooLargeError: more than ``max_bytes``.
    """
    if stat.S_ISDIR(st.st_mode):
        raise IsADirectoryError(errno.EISDIR, 'is a folder, not a file', str(path))
    if not stat.S_ISREG(st.st_mode):
        raise NotRegularFileError(errno.EINVAL, 'is %s, not a regular file; refusing to open it'
                                  % file_kind(st.st_mode), str(path))
    if max_bytes is not None and st.st_size > max_bytes:
        raise FileTooLargeError(errno.EFBIG, 'holds %d bytes, more than the %d allowed; refusing to read it'
                                % (st.st_size, max_bytes), str(path))


def is_regular(path: PathLike) -> bool:
    """True when ``path`` resolves to a regular file (False for a missing path, a FIFO, ...)."""
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def open_regular(path: PathLike, max_bytes: Optional[int] = None) -> BinaryIO:
    """Opens ``path`` for reading in binary mode, only when it is a regular file.

    Args:
        path: the file (symlinks are followed: what counts is what it resolves to).
        max_bytes: refuse a file larger than this (None: any size).

    Returns:
        a binary file object (blocking, unbuffered reads are not needed: a regular file
        never blocks).

    Raises:
        FileNotFoundError, PermissionError, ...: as ``open`` would.
        IsADirectoryError, NotRegularFileError, FileTooLargeError: see :func:`check_regular`.
        OSError (EINVAL): a path holding a NUL byte, which no file can be named (``os.stat``
            itself raises ValueError there, which callers reading a file do not expect).
    """
    if '\0' in os.fsdecode(path):
        raise OSError(errno.EINVAL, 'a path cannot hold a NUL byte', os.fsdecode(path).replace('\0', '\\0'))
    check_regular(path, os.stat(path), max_bytes)
    # O_NONBLOCK: should the path have become a FIFO since the stat, the open returns at
    # once instead of waiting for a writer; fstat below then refuses it.
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, 'O_NOCTTY', 0) | getattr(os, 'O_CLOEXEC', 0))
    try:
        check_regular(path, os.fstat(fd), max_bytes)
        os.set_blocking(fd, True)
        return os.fdopen(fd, 'rb')
    except BaseException:
        os.close(fd)
        raise


def read_bytes(path: PathLike, max_bytes: int) -> bytes:
    """The whole content of a regular file of at most ``max_bytes`` bytes.

    Raises:
        OSError: as :func:`open_regular`; FileTooLargeError also when the file grew past
            the bound while it was read.
    """
    with open_regular(path, max_bytes) as f:
        data = f.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise FileTooLargeError(errno.EFBIG, 'holds more than the %d bytes allowed; refusing to read it'
                                % max_bytes, str(path))
    return data


def read_text(path: PathLike, max_bytes: int, encoding: str = 'utf-8') -> str:
    """The whole content of a regular file as text (see :func:`read_bytes`).

    Raises:
        OSError: see :func:`read_bytes`.
        UnicodeDecodeError: the bytes are not ``encoding``.
    """
    return read_bytes(path, max_bytes).decode(encoding)


# A JSON string (escapes included); what is left once strings are removed cannot hide a
# bracket. The unrolled form never backtracks.
_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"', re.S)
_NOT_BRACKET = re.compile(r'[^\[\]{}]+')


def json_depth(text: str) -> int:
    """How deep arrays and objects nest in JSON ``text`` (0 for a scalar), in linear time.

    Counted without parsing, so it is right for valid JSON and an upper bound of no
    consequence for invalid JSON (which the parser then refuses anyway).
    """
    brackets = _NOT_BRACKET.sub('', _JSON_STRING.sub('', text))
    return max(itertools.accumulate(1 if c in '[{' else -1 for c in brackets), default=0)


def loads_json(text: Union[str, bytes, bytearray], max_depth: int = MAX_JSON_DEPTH) -> Any:
    """``json.loads(text)``, refusing a document nested deeper than ``max_depth``.

    Raises:
        JSONDepthError: nested too deep (checked before parsing: no RecursionError).
        ValueError: not valid JSON (``json.JSONDecodeError``).
    """
    if isinstance(text, (bytes, bytearray)):
        text = text.decode('utf-8')
    depth = json_depth(text)
    if depth > max_depth:
        raise JSONDepthError('arrays and objects nest %d deep, more than the %d allowed' % (depth, max_depth))
    return json.loads(text)
