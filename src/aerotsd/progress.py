"""Progress of long work (steady iterations, forced cycles, responses, flutter sweeps).

On a terminal a live bar (rich) per stage; in a log (not a terminal) one line per stage when it
ends, ``<stage>: <done>/<total> <unit> in <s> s [<note>]``; ``quiet``: nothing. The library
reports through a :class:`Progress` passed in (default: :data:`SILENT`), never through globals::

    with progress.stage("steady", total=max_iter, unit="iterations") as st:
        for it in ...:
            st.advance(note=f"rms {rms:.2e}")
"""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager

__all__ = ["Progress", "Stage", "SILENT"]


class Stage:
    """One stage of work: ``advance`` after each unit, ``note`` for the latest state."""

    def __init__(self, progress: "Progress", name: str, total: int | None, unit: str):
        self.progress, self.name, self.total, self.unit = progress, name, total, unit
        self.done = 0
        self.note_text = ""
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

    def summary(self) -> str:
        count = f"{self.done}/{self.total}" if self.total is not None else f"{self.done}"
        tail = f" [{self.note_text}]" if self.note_text else ""
        return f"{self.name}: {count} {self.unit} in {time.perf_counter() - self.t0:.1f} s{tail}"


class Progress:
    """``quiet``: report nothing; ``interactive``: live bars (default: the stream is a terminal)."""

    def __init__(self, quiet: bool = False, stream=None, interactive: bool | None = None):
        self.quiet = quiet
        self.stream = stream if stream is not None else sys.stderr
        if interactive is None:
            interactive = bool(getattr(self.stream, "isatty", lambda: False)())
        self.interactive = interactive and not quiet

    @contextmanager
    def stage(self, name: str, total: int | None = None, unit: str = "steps"):
        st = Stage(self, name, total, unit)
        if self.quiet:
            yield st
            return
        if self.interactive:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress as Bar, TextColumn, TimeElapsedColumn

            bar = Bar(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn(unit),
                      TimeElapsedColumn(), TextColumn("{task.fields[note]}"),
                      console=Console(file=self.stream), transient=False)
            with bar:
                st._bar, st._task = bar, bar.add_task(name, total=total, note="")
                try:
                    yield st
                finally:
                    st._bar = None
            return
        try:
            yield st
        finally:
            print(st.summary(), file=self.stream, flush=True)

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
