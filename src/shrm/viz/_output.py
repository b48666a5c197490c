"""Output files written whole or not at all.

A picture is written to a temporary file next to its destination, which replaces the
destination only once it is complete; on any error the temporary file is deleted and the
destination is left as it was (absent, or its previous content).
"""
import contextlib
import os
import tempfile
from pathlib import Path

from ..errors import ShrmError


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def output_file(path):
    """Yield a temporary path (same directory and suffix as ``path``) to write; when the block
    ends without error it becomes ``path`` (an atomic rename, permissions as for a new file),
    else it is deleted.  A file that cannot be written is a ShrmError naming ``path``."""
    real = Path(os.path.realpath(path))
    if real.is_dir():
        raise ShrmError(f"{path}: cannot write: it is a directory")
    if real.exists() and not os.access(real, os.W_OK):
        raise ShrmError(f"{path}: cannot write: permission denied")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{real.name}.", suffix=real.suffix, dir=real.parent)
    except OSError as e:
        raise ShrmError(f"{path}: cannot write: {e.strerror or e}") from None
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, real)
    except OSError as e:
        raise ShrmError(f"{path}: cannot write: {e.strerror or e}") from None
    finally:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
