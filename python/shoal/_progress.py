"""The progress bar of a sweep: tqdm's when it is installed (on a terminal
and in a notebook), else a line of text redrawn on stderr."""

from __future__ import annotations

import sys
import time
from typing import Any, Optional


def interactive() -> bool:
    """Whether someone is watching: stderr is a terminal, or this runs in a
    Jupyter kernel."""
    try:
        if sys.stderr is not None and sys.stderr.isatty():
            return True
    except (AttributeError, ValueError):
        pass
    return "ipykernel" in sys.modules


class Bar:
    """``bar(done, total)`` draws the bar; ``bar.close()`` ends it."""

    def __init__(self, total: int) -> None:
        self.total = total
        self.started = time.monotonic()
        self._tqdm: Optional[Any] = None
        try:
            from tqdm.auto import tqdm

            self._tqdm = tqdm(total=total, unit="run", desc="sweep")
        except ImportError:
            self._tqdm = None
        self._done = 0

    def __call__(self, done: int, total: int) -> None:
        if self._tqdm is not None:
            self._tqdm.update(done - self._done)
            self._done = done
            return
        self._done = done
        t = max(time.monotonic() - self.started, 1e-9)
        rate = done / t
        left = (total - done) / rate if rate > 0 else float("nan")
        width = 30
        filled = int(width * done / max(total, 1))
        line = (
            f"\rsweep [{'#' * filled}{'.' * (width - filled)}] {done}/{total} runs"
            f"  {rate:.0f} runs/s  {t:.0f} s elapsed, {left:.0f} s left"
        )
        sys.stderr.write(line)
        sys.stderr.flush()

    def close(self) -> None:
        if self._tqdm is not None:
            self._tqdm.close()
        else:
            sys.stderr.write("\n")
            sys.stderr.flush()


def auto(total: int) -> Optional[Bar]:
    """A bar when someone is watching, else None."""
    return Bar(total) if interactive() else None
