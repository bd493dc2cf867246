"""SIGTERM handled like SIGINT: a batch scheduler's SIGTERM (sent before its SIGKILL) raises
``Terminated``, a KeyboardInterrupt, in the main thread, so that every path that keeps what was
computed on Ctrl-C keeps it on SIGTERM too: the run's file with status ``interrupted`` and the
signal named, a sweep's finished runs and summary. Exit status 128 + the signal's number (130 for
SIGINT, 143 for SIGTERM), as a shell reports it."""
from __future__ import annotations

import contextlib
import os
import signal
import threading

#: the signals a run keeps its file on
SIGNALS = (signal.SIGINT, signal.SIGTERM)
_deferring = threading.local()


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived (raised by the handler ``install`` sets)."""


def _raise(signum, frame):
    raise Terminated()


def install() -> None:
    """Raise ``Terminated`` on SIGTERM (the main thread only; elsewhere a no-op)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _raise)


def name(exc: BaseException) -> str:
    """The signal behind a KeyboardInterrupt: "SIGTERM" or "SIGINT"."""
    return "SIGTERM" if isinstance(exc, Terminated) else "SIGINT"


def message(exc: BaseException) -> str:
    """The status message of a run it ended."""
    return "interrupted by SIGTERM" if isinstance(exc, Terminated) else "interrupted by the user (SIGINT)"


def exit_status(sig: str | BaseException) -> int:
    """128 + the signal's number: 130 for SIGINT, 143 for SIGTERM."""
    sig = name(sig) if isinstance(sig, BaseException) else sig
    return 128 + int(signal.SIGTERM if sig == "SIGTERM" else signal.SIGINT)


def exit_status_of(status_message: str) -> int:
    """The exit status of an interrupted run from its status message (``message``)."""
    return exit_status("SIGTERM" if "SIGTERM" in status_message else "SIGINT")


@contextlib.contextmanager
def deferred():
    """SIGINT and SIGTERM taken when the block ends, not inside it: their handlers are replaced by
    ones that note the signal, and the original handler of the first one noted runs at the end
    (raising KeyboardInterrupt or Terminated there). A Python handler runs in the main thread
    wherever the signal was delivered (a library's own threads included), so masking the signal
    alone cannot keep an exception out of code that must not be cut, such as the wait for the
    threads of a split launch (gelparticles.threads). Re-entrant; outside the main thread a no-op."""
    if threading.current_thread() is not threading.main_thread() or getattr(_deferring, "on", False):
        yield
        return
    noted = []
    old = {}
    for sig in SIGNALS:
        old[sig] = signal.signal(sig, lambda signum, frame: noted.append(signum))
    _deferring.on = True
    try:
        yield
    finally:
        _deferring.on = False
        for sig, handler in old.items():
            signal.signal(sig, handler)
        if noted:
            handler = old[noted[0]]
            if callable(handler):
                handler(noted[0], None)
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), noted[0])
