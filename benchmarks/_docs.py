"""Shared by the benchmarks: write one marked section of docs/benchmarks.md."""

from __future__ import annotations

import os
import platform
import re
import statistics
import time
from collections.abc import Iterable
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs" / "benchmarks.md"
HEADER = """# Benchmarks

Each section is written by its script (`--write-docs`) from one run on the machine it names;
figures are medians unless said otherwise. The machine has 2 cores and is shared, so timings
are noisy: compare the ratios measured within one run.
"""


def machine() -> str:
    """A one-line description of this machine."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def stamp() -> str:
    """`Machine: <this machine>; <today's date>`, the line every section names its run with."""
    return f"Machine: {machine()}; {time.strftime('%Y-%m-%d')}."


STAMPED = re.compile(r"Machine: .+\d{4}-\d{2}-\d{2}", re.DOTALL)


def replace_section(name: str, text: str) -> None:
    """Put `text` between `<!-- name:start -->` and `<!-- name:end -->` in docs/benchmarks.md.

    A text that does not name its machine and date (`Machine: ...` and a YYYY-MM-DD date) gets
    `stamp()` after its heading; tests/test_docs.py checks every section has them.
    """
    if not STAMPED.search(text):
        head, sep, rest = text.strip().partition("\n")
        text = (
            f"{head}\n\n{stamp()}\n{rest}"
            if sep and head.startswith("#")
            else stamp() + "\n\n" + text
        )
    old = DOCS.read_text() if DOCS.exists() else HEADER
    start, end = f"<!-- {name}:start -->", f"<!-- {name}:end -->"
    block = f"{start}\n{text.strip()}\n{end}"
    if start in old and end in old:
        new = old[: old.index(start)] + block + old[old.index(end) + len(end) :]
    else:
        new = old.rstrip() + "\n\n" + block + "\n"
    DOCS.write_text(new)


def median_present(xs: Iterable[float | None]) -> float | None:
    """Median of the values that are not None (episodes that measured it), or None."""
    v = [x for x in xs if x is not None]
    return statistics.median(v) if v else None
