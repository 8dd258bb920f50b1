"""MkDocs hooks of the site (mkdocs.yml, ``hooks``): the docstrings' Sphinx roles
(``:mod:`~hsrwalk.sim.engines```, ``:func:`rollout```) become links into the API reference where the
target is one of its objects (mkdocs-autorefs resolves them), and plain code where it is not."""

from __future__ import annotations

import re
from typing import Any

#: A role as the docstring's Markdown renders it: ``:func:<code>~a.b.c</code>``.
ROLE = re.compile(
    r":(?:mod|func|class|meth|attr|data|exc|obj|const):<code>(~?)([\w.]+)(\(\))?</code>"
)


def _autoref(m: re.Match[str]) -> str:
    short, target, call = m.group(1), m.group(2), m.group(3) or ""
    title = (target.rsplit(".", 1)[-1] if short else target) + call
    return f'<autoref identifier="{target}" optional><code>{title}</code></autoref>'


def on_page_content(html: str, **_: Any) -> str:
    """The page's HTML with every role an optional cross-reference."""
    return ROLE.sub(_autoref, html)
