"""Progress of long work (steady iterations, forced cycles, responses, flutter sweeps).

On a terminal a live bar (rich) per stage, nested stages as further bars below the outer one
(a finished inner stage leaves its summary line above the bars); in a log (not a terminal) one
line per stage when it ends, ``<stage>: <done>/<total> <unit> in <s> s [<note>]`` (``, stopped
(<error>)`` added when the stage ended by an exception); ``quiet``: nothing. The library reports
through a :class:`Progress` passed in (default: :data:`SILENT`), never through globals.

A stage is driven either by ``advance`` calls::

    with progress.stage("flutter points", total=len(points), unit="Mach points") as st:
        for p in points:
            ...
            st.advance(note=f"M {p.mach}")

or by ``count`` (and ``note``) callables that read the state of work it does not own, such as the
length of a history that a solver loop fills; on a terminal they are polled by a thread every
``poll_s`` seconds, in a log read once at the end::

    with progress.stage("steady", total=max_iter, unit="iterations", count=lambda: h.iterations,
                        note=lambda: f"rms {h.rms[-1]:.2e}" if h.rms else ""):
        solve_steady(..., history=h)

Display never disturbs the work: an exception in ``count`` or ``note`` only blanks the display.
"""

from __future__ import annotations

import sys
import threading
import time
from contextlib import contextmanager

__all__ = ["Progress", "Stage", "SILENT"]


def _safe(fn, default):
    try:
        return fn()
    except Exception:          # noqa: BLE001 -- a display must not stop the computation it shows
        return default


class Stage:
    """One stage of work: ``advance`` after each unit, ``note`` for the latest state; or driven
    by ``count`` / ``note`` callables (:meth:`sync`)."""

    def __init__(self, progress: "Progress", name: str, total: int | None, unit: str, count=None, note=None):
        self.progress, self.name, self.total, self.unit = progress, name, total, unit
        self.count_fn, self.note_fn = count, note
        self.done = 0
        self.note_text = ""
        self.stopped: str | None = None      # the exception that ended the stage, if any
        self.t0 = time.perf_counter()
        self._bar = None
        self._task = None

    def advance(self, n: int = 1, note: str | None = None) -> None:
        self.done += n
        if note is not None:
            self.note_text = note
        if self._bar is not None:
            self._bar.update(self._task, advance=n, note=self.note_text)

    def note(self, text: str) -> None:
        self.note_text = text
        if self._bar is not None:
            self._bar.update(self._task, note=text)

    def sync(self) -> None:
        """Read ``count`` and ``note`` (where given) and show them."""
        if self.count_fn is not None:
            self.done = int(_safe(self.count_fn, self.done))
        if self.note_fn is not None:
            self.note_text = str(_safe(self.note_fn, self.note_text))
        if self._bar is not None:
            self._bar.update(self._task, completed=self.done, note=self.note_text)

    def summary(self) -> str:
        count = f"{self.done}/{self.total}" if self.total is not None else f"{self.done}"
        tail = f" [{self.note_text}]" if self.note_text else ""
        end = f", stopped ({self.stopped})" if self.stopped else ""
        return f"{self.name}: {count} {self.unit} in {time.perf_counter() - self.t0:.1f} s{tail}{end}"


class Progress:
    """``quiet``: report nothing; ``interactive``: live bars (default: the stream is a terminal).
    ``poll_s``: seconds between two readings of a stage's ``count`` on a terminal."""

    def __init__(self, quiet: bool = False, stream=None, interactive: bool | None = None, poll_s: float = 0.5):
        self.quiet = quiet
        self.stream = stream if stream is not None else sys.stderr
        if interactive is None:
            interactive = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interactive = interactive and not quiet
        self.poll_s = poll_s
        self._bar = None            # the live display shared by nested stages (terminal)

    def _live(self):
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress as Bar, TextColumn, TimeElapsedColumn

        return Bar(TextColumn("{task.description}", markup=False), BarColumn(), MofNCompleteColumn(),
                   TextColumn("{task.fields[unit]}", markup=False), TimeElapsedColumn(),
                   TextColumn("{task.fields[note]}", markup=False), console=Console(file=self.stream),
                   transient=False, refresh_per_second=4,
                   # printed lines (a run's log) go above the bars only when they are for the terminal
                   # too: a log redirected to a file stays in the file
                   redirect_stdout=bool(getattr(sys.stdout, "isatty", lambda: False)()),
                   redirect_stderr=self.stream is sys.stderr)

    @contextmanager
    def stage(self, name: str, total: int | None = None, unit: str = "steps", count=None, note=None):
        """One stage of ``total`` ``unit``; ``count()``: units done so far, ``note()``: the latest
        state (optional callables, module docstring)."""
        st = Stage(self, name, total, unit, count=count, note=note)
        if self.quiet:
            yield st
            return
        close = self._open_live(st) if self.interactive else self._open_plain(st)
        try:
            yield st
        except BaseException as exc:
            st.stopped = type(exc).__name__
            raise
        finally:
            close()

    def _open_plain(self, st):
        """Non-interactive output: one summary line when the stage ends; returns the closer."""
        def close():
            st.sync()
            print(st.summary(), file=self.stream, flush=True)
        return close

    def _open_live(self, st):
        """A live bar for the stage (the outer stage owns the display) and, with ``count`` or
        ``note`` callables, a thread polling them; returns the closer."""
        outer = self._bar is None
        if outer:
            self._bar = self._live()
            self._bar.start()
        bar = self._bar
        st._bar, st._task = bar, bar.add_task(st.name, total=st.total, note="", unit=st.unit)
        stop = threading.Event()
        poller = None
        if st.count_fn is not None or st.note_fn is not None:
            def poll():
                while not stop.wait(self.poll_s):
                    st.sync()

            poller = threading.Thread(target=poll, name=f"progress {st.name}", daemon=True)
            poller.start()

        def close():
            stop.set()
            if poller is not None:
                poller.join()
            st.sync()
            st._bar = None
            if outer:
                bar.stop()
                self._bar = None
            else:                       # an inner stage: its line stays above the live bars
                bar.remove_task(st._task)
                bar.console.print(st.summary(), markup=False, highlight=False)
        return close

    def track(self, items, name: str, unit: str = "items", note=None):
        """Iterate ``items`` inside one stage; ``note(item)`` labels the item being worked on."""
        items = list(items)
        with self.stage(name, total=len(items), unit=unit) as st:
            for it in items:
                if note is not None:
                    st.note(note(it))
                yield it
                st.advance()


#: the default of library functions: no output
SILENT = Progress(quiet=True)
