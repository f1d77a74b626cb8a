#!/usr/bin/env python
"""Write each door strategy's mermaid diagram (from its transition table in
`dooropen.opener.STRATEGIES`) into docs/state-machine.md, between the markers
`<!-- diagram:NAME:start -->` and `<!-- diagram:NAME:end -->` (a strategy without markers
gets a new section at the end of the diagrams).

    python scripts/draw_state_machine.py [--check]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from transitions.extensions.diagrams import GraphMachine

from dooropen.opener import STRATEGIES, State, Strategy

DOC = Path(__file__).resolve().parents[1] / "docs" / "state-machine.md"
ALL_END = "<!-- diagrams:end -->"


def markers(name: str) -> tuple[str, str]:
    return f"<!-- diagram:{name}:start -->", f"<!-- diagram:{name}:end -->"


def diagram(strategy: Strategy) -> str:
    """The mermaid diagram of a strategy's whole transition table."""

    class _Model:
        pass

    model = _Model()
    GraphMachine(
        model=model,
        states=strategy.states,
        transitions=[list(t) for t in strategy.transitions],
        initial=State.IDLE,
        auto_transitions=False,
        graph_engine="mermaid",
        title=strategy.name,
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


def render(text: str) -> str:
    """The doc with every strategy's diagram redrawn."""
    for name, strategy in STRATEGIES.items():
        start, end = markers(name)
        block = f"{start}\n{diagram(strategy)}\n{end}"
        if start in text:
            text = text[: text.index(start)] + block + text[text.index(end) + len(end) :]
        else:
            head = f"### `{name}`: {strategy.summary}\n\n"
            text = text.replace(ALL_END, f"{head}{block}\n\n{ALL_END}")
    return text


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="fail if the doc is out of date")
    args = ap.parse_args()
    text = DOC.read_text()
    new = render(text)
    if args.check:
        if new != text:
            print(f"{DOC} is out of date: run python scripts/draw_state_machine.py")
        return 0 if new == text else 1
    DOC.write_text(new)
    print(f"wrote {DOC}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
