"""Progress on the terminal for the command line's long steps (silent when stderr is no terminal,
so piped and captured output stays as it was)."""

from __future__ import annotations

import threading
import time


class ProgressBar:
    """A one-line progress bar with ETA on a terminal; silent otherwise."""

    def __init__(self, stream):
        self.stream = stream
        self.active = stream.isatty()

    def __call__(self, fraction: float, eta_s: float) -> None:
        if not self.active:
            return
        n = int(30 * min(max(fraction, 0.0), 1.0))
        self.stream.write(f"\r[{'#' * n}{'.' * (30 - n)}] {100 * fraction:5.1f} %  ETA {eta_s:5.1f} s ")
        self.stream.flush()

    def close(self) -> None:
        if self.active:
            self.stream.write("\n")
            self.stream.flush()


class Ticker:
    """``with Ticker(stream, "what")``: on a terminal, "what ... 12 s" updated twice a second while the
    block runs, then cleared; silent otherwise, or when ``what`` is None."""

    def __init__(self, stream, what: str | None, every_s: float = 0.5):
        self.stream, self.what, self.every_s = stream, what, every_s
        self.active = what is not None and stream.isatty()
        self._stop = threading.Event()
        self._thread = None

    def _run(self) -> None:
        t0 = time.perf_counter()
        while not self._stop.wait(self.every_s):
            self.stream.write(f"\r{self.what} ... {time.perf_counter() - t0:4.0f} s ")
            self.stream.flush()

    def __enter__(self):
        if self.active:
            self.stream.write(f"{self.what} ...")
            self.stream.flush()
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc):
        if self._thread is not None:
            self._stop.set()
            self._thread.join()
            self.stream.write("\r" + " " * (len(self.what) + 12) + "\r")
            self.stream.flush()
        return False
