"""Progress lines with an estimate of the time left, for long steps.

Prints to stderr at most every ``interval`` seconds (and at the end), e.g.::

    porosity: 3.0e+06/1.0e+07 points (30 %), 2.1 s elapsed, ~4.9 s left
"""
import sys
import time


#: Default ``stream``: the sys.stderr of the moment a Progress is made (not of the import, so a
#: replaced stderr -- a test's capture, a redirect -- is followed).
STDERR = object()


class Progress:
    """Report progress of ``total`` units of work labelled ``label``.

    >>> p = Progress(100, "demo", stream=None)
    >>> p.update(50); p.done()
    """

    def __init__(self, total, label, unit="", interval=2.0, stream=STDERR):
        self.total = max(float(total), 1.0)
        self.label = label
        self.unit = unit
        self.interval = interval
        self.stream = sys.stderr if stream is STDERR else stream
        self.start = time.monotonic()
        self.last = self.start
        self.count = 0.0

    def _line(self, now):
        elapsed = now - self.start
        frac = min(self.count / self.total, 1.0)
        left = elapsed * (1.0 - frac) / frac if frac > 0 else float("nan")
        unit = (" " + self.unit) if self.unit else ""
        return (f"{self.label}: {self.count:.3g}/{self.total:.3g}{unit} ({100 * frac:.0f} %), "
                f"{elapsed:.1f} s elapsed, ~{left:.1f} s left")

    def update(self, n=1):
        """Add ``n`` units of finished work; print if ``interval`` seconds have passed."""
        self.count += n
        now = time.monotonic()
        if self.stream is not None and now - self.last >= self.interval:
            self.last = now
            print(self._line(now), file=self.stream, flush=True)

    def done(self):
        """Print the final line (total time)."""
        if self.stream is not None:
            elapsed = time.monotonic() - self.start
            print(f"{self.label}: done, {self.count:.3g} {self.unit} in {elapsed:.1f} s".replace("  ", " "),
                  file=self.stream, flush=True)
