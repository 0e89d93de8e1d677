"""pybullet without its banner: ``from quadnav.bullet import pybullet, connect_direct``.

pybullet's C code prints "pybullet build time: ..." when it is imported, with C's printf on
the process's standard output (file descriptor 1, not ``sys.stdout``; a pipe holds it in C's
buffer until the process exits), so every quadnav command would end or start with it. Here
pybullet is imported with descriptors 1 and 2 pointed at /dev/null and C's buffer flushed
before they are pointed back. Every quadnav module imports pybullet from here, and opens
its clients with ``connect_direct`` (DIRECT mode, no GUI, equally quiet).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys


def connect_direct() -> int:
    """A new pybullet DIRECT (no GUI) client id, connected without the banner."""
    with _quiet_stdout():
        return pybullet.connect(pybullet.DIRECT)


@contextlib.contextmanager
def _quiet_stdout():
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = [os.dup(1), os.dup(2)]
    except OSError:  # no standard streams to silence
        yield
        return
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            os.dup2(null.fileno(), 2)
            try:
                yield
            finally:
                with contextlib.suppress(OSError, AttributeError):  # no C library: no buffer
                    ctypes.CDLL(None).fflush(None)
    finally:
        for fd, copy in enumerate(saved, start=1):
            os.dup2(copy, fd)
            os.close(copy)


with _quiet_stdout():
    import pybullet
