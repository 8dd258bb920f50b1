"""Write the API reference's pages, docs/api/*.md: an index of the sub-packages with the package's
own modules, then one page per sub-package with a ``::: module`` entry for each of its public
modules (mkdocstrings renders each from its docstrings; tests/test_docs_api.py checks the list).

Run: python tools/api_pages.py   (after adding, moving or removing a module)
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "hsrwalk"
API = ROOT / "docs" / "api"


def module_name(path: Path) -> str:
    """``hsrwalk/sim/walk/rollout.py`` -> ``hsrwalk.sim.walk.rollout`` (a package: its name)."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def public(path: Path) -> bool:
    """Neither the module nor a package above it is private (``_name``; ``__main__`` too)."""
    return not any(p.startswith("_") for p in module_name(path).split("."))


def summary(path: Path) -> str:
    """The first paragraph of a module's docstring, on one line."""
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    return " ".join(doc.strip().split("\n\n")[0].split())


def index_page(packages: list[Path]) -> str:
    lines = ["# API reference", "",
             "Generated from the docstrings by mkdocstrings (griffe reads the sources: nothing is",
             "imported). One page per sub-package of `hsrwalk`; the package's own modules are below.",
             "", "| sub-package | what it holds |", "|---|---|"]  # fmt: skip
    lines += [
        f"| [`hsrwalk.{d.name}`]({d.name}.md) | {summary(d / '__init__.py')} |" for d in packages
    ]
    lines += ["", "::: hsrwalk", "    options:", "      members: false", ""]
    top = sorted(p for p in PACKAGE.glob("*.py") if public(p) and p.name != "__init__.py")
    for p in top:
        lines += [f"::: {module_name(p)}", ""]
    return "\n".join(lines).rstrip() + "\n"


def package_page(package: Path) -> str:
    """The sub-package's docstring, then each nested package followed by its modules."""
    modules = [p for p in package.rglob("*.py") if public(p)]
    modules.sort(
        key=lambda p: (p.relative_to(package).parent.parts, p.name != "__init__.py", p.name)
    )
    lines = [f"# {module_name(package / '__init__.py')}", ""]
    for p in modules:
        lines.append(f"::: {module_name(p)}")
        if p == package / "__init__.py":
            lines += ["    options:", "      show_root_heading: false"]
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def main() -> None:
    packages = sorted(d for d in PACKAGE.iterdir() if (d / "__init__.py").is_file())
    API.mkdir(parents=True, exist_ok=True)
    (API / "index.md").write_text(index_page(packages), encoding="utf-8")
    for d in packages:
        (API / f"{d.name}.md").write_text(package_page(d), encoding="utf-8")
    print(f"wrote {API / 'index.md'} and {len(packages)} sub-package pages")


if __name__ == "__main__":
    main()
