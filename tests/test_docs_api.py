"""The API reference (docs/api/*.md) lists every public module of hsrwalk, and only modules that
exist: `mkdocs build --strict` renders each listed one from its docstring."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _public_modules() -> set[str]:
    found = set()
    for p in (ROOT / "hsrwalk").rglob("*.py"):
        parts = list(p.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if not any(x.startswith("_") for x in parts):
            found.add(".".join(parts))
    return found


def test_every_public_module_is_in_the_api_reference():
    listed = set()
    for page in (ROOT / "docs" / "api").glob("*.md"):
        listed |= set(re.findall(r"^::: (\S+)$", page.read_text(), re.M))
    modules = _public_modules()
    assert not modules - listed, f"not in docs/api/: {sorted(modules - listed)}"
    assert not listed - modules, f"in docs/api/ but not in hsrwalk/: {sorted(listed - modules)}"
