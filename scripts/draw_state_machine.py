#!/usr/bin/env python
"""Write the state machine's mermaid diagram (from `dooropen.opener.TRANSITIONS`) into
docs/state-machine.md, between the markers `<!-- diagram:start -->` and `<!-- diagram:end -->`.

    python scripts/draw_state_machine.py [--check]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from transitions.extensions.diagrams import GraphMachine

from dooropen.opener import TRANSITIONS, State

DOC = Path(__file__).resolve().parents[1] / "docs" / "state-machine.md"
START, END = "<!-- diagram:start -->", "<!-- diagram:end -->"


def diagram() -> str:
    class _Model:
        pass

    model = _Model()
    GraphMachine(
        model=model,
        states=State,
        transitions=[list(t) for t in TRANSITIONS],
        initial=State.IDLE,
        auto_transitions=False,
        graph_engine="mermaid",
        title="DoorOpener",
    )
    lines = [
        ln
        for ln in model.get_graph().draw(None).splitlines()  # type: ignore[attr-defined]
        if not ln.strip().startswith(("classDef", "Class "))
    ]
    body = "\n".join(lines).strip()
    if body.startswith("---\n"):  # mermaid front matter is YAML: name the title
        head, _, rest = body[4:].partition("\n---\n")
        body = f"---\ntitle: {head.strip()}\n---\n{rest}"
    return "```mermaid\n" + body + "\n```"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail if the doc is out of date")
    args = ap.parse_args()
    text = DOC.read_text()
    new = text[: text.index(START) + len(START)] + "\n" + diagram() + "\n" + text[text.index(END) :]
    if args.check:
        return 0 if new == text else 1
    DOC.write_text(new)
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
