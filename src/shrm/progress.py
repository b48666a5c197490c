"""A minimal progress bar on stderr: shown only on a terminal and never under --json."""
import sys
import time


class Progress:
    """Call ``update(done, total)``; ``close()`` at the end.  Silent unless ``enabled``."""

    def __init__(self, label, enabled=None, stream=None):
        self.stream = stream or sys.stderr
        if enabled is None:
            enabled = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.enabled = enabled
        self.label = label
        self.t0 = time.monotonic()
        self._last = 0.0

    def update(self, done, total):
        if not self.enabled:
            return
        now = time.monotonic()
        if done < total and now - self._last < 0.1:
            return
        self._last = now
        width = 30
        frac = done / total if total else 1.0
        bar = "#" * int(width * frac) + "-" * (width - int(width * frac))
        self.stream.write(f"\r{self.label} [{bar}] {done}/{total} {now - self.t0:5.1f}s")
        self.stream.flush()

    def __call__(self, done, total):
        self.update(done, total)

    def close(self):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
