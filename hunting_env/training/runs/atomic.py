"""Writing results whole or not at all: write to a temporary file beside the target, then rename
(``os.replace`` is atomic on POSIX and Windows), so an interrupted run never leaves a half-written
checkpoint, table or figure behind."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path: str | Path):
    """Yields a temporary path with the same suffix; on success it replaces ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(handle)
    try:
        yield Path(tmp)
        # mkstemp makes the file 0600; give it the mode an ordinary open() would (the umask's)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def save_with(save: Callable[[str], None], path: str | Path) -> Path:
    """Call ``save(temporary_path)`` (e.g. ``model.save``) and move the result to ``path``."""
    with atomic_path(path) as tmp:
        save(str(tmp))
    return Path(path)
