"""Turn Ctrl-C / SIGTERM into a polite stop request, so a run ends with a final checkpoint."""

from __future__ import annotations

import signal
import threading


class StopRequest:
    """Context manager: the first SIGINT/SIGTERM sets :attr:`requested`; a second one raises."""

    def __init__(self):
        self.requested = False
        self.signal_name = ""
        self._old: dict[int, object] = {}

    def _handler(self, signum, frame):
        if self.requested:  # second signal: the user insists
            raise KeyboardInterrupt
        self.requested = True
        self.signal_name = signal.Signals(signum).name

    def __enter__(self) -> StopRequest:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
        self._old.clear()
