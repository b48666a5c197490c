"""A minimal progress bar on stderr: shown only on a terminal and never under --json."""
import sys
import time

#: the longest progress line (characters), so that it fits an 80-column terminal on one line
LINE_WIDTH_MAX = 79


class Progress:
    """Call ``update(done, total)`` (or ``update(done, total, note)``: a word on what runs now);
    ``close()`` at the end.  Silent unless ``enabled`` (default: ``stream`` is a terminal)."""

    def __init__(self, label, enabled=None, stream=None):
        self.stream = stream or sys.stderr
        if enabled is None:
            enabled = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.enabled = enabled
        self.label = label
        self.t0 = time.monotonic()
        self._last = 0.0
        self._note = ""
        self._width = 0

    def update(self, done, total, note=""):
        if not self.enabled:
            return
        now = time.monotonic()
        if done < total and now - self._last < 0.1 and note == self._note:
            return
        self._last = now
        width = 30
        frac = done / total if total else 1.0
        bar = "#" * int(width * frac) + "-" * (width - int(width * frac))
        line = f"{self.label} [{bar}] {done}/{total} {now - self.t0:5.1f}s" + (f" {note}" if note else "")
        line = line[:LINE_WIDTH_MAX]
        self.stream.write("\r" + line + " " * max(0, self._width - len(line)))  # blank a longer last line
        self.stream.flush()
        self._note, self._width = note, len(line)

    def __call__(self, done, total, note=""):
        self.update(done, total, note)

    def close(self):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
