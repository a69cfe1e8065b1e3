"""The README's tables of tests and strategies, generated from simcore's registries.

    python scripts/registry_tables.py           # print them
    python scripts/registry_tables.py --write   # rewrite the README's generated blocks

tests/simcore/test_registries.py checks that the README holds what this prints.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from simcore.procedures import PROCEDURES  # noqa: E402
from simcore.strategies import STRATEGIES  # noqa: E402

README = Path(__file__).resolve().parents[1] / "README.md"


def tests_table() -> str:
    rows = ["| test | what | kind | figures |", "|---|---|---|---|"]
    for p in PROCEDURES.entries():
        figures = ", ".join(
            f"`{f.key}`" + (f" ({f.unit})" if f.unit else "") for f in p.figures if f.headline
        )
        rows.append(f"| `{p.name}` | {p.label}. {p.description} | {p.kind} | {figures} |")
    return "\n".join(rows)


def strategies_table() -> str:
    rows = ["| strategy | name | what | tests |", "|---|---|---|---|"]
    for s in STRATEGIES.entries():
        scope = "all" if s.causal else "energy cycles only"
        rows.append(f"| **{s.name}** | {s.label} | {s.description} | {scope} |")
    return "\n".join(rows)


BLOCKS = {"tests": tests_table, "strategies": strategies_table}


def block(name: str) -> str:
    return f"<!-- registry:{name} -->\n{BLOCKS[name]()}\n<!-- /registry:{name} -->"


def rewrite(text: str) -> str:
    for name in BLOCKS:
        pattern = re.compile(rf"<!-- registry:{name} -->.*?<!-- /registry:{name} -->", re.S)
        text = pattern.sub(lambda m, n=name: block(n), text)
    return text


if __name__ == "__main__":
    if "--write" in sys.argv:
        README.write_text(rewrite(README.read_text()))
    else:
        print("\n\n".join(block(name) for name in BLOCKS))
