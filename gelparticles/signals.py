"""SIGTERM handled like SIGINT: a batch scheduler's SIGTERM (sent before its SIGKILL) raises
``Terminated``, a KeyboardInterrupt, in the main thread, so that every path that keeps what was
computed on Ctrl-C keeps it on SIGTERM too: the run's file with status ``interrupted`` and the
signal named, a sweep's finished runs and summary. Exit status 128 + the signal's number (130 for
SIGINT, 143 for SIGTERM), as a shell reports it."""
from __future__ import annotations

import signal
import threading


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
