"""tools/readme_tables.py: every generated table of the README and the docs matches the shipped run
files, and a table edited by hand is found (named by file and region) and rebuilt."""

from __future__ import annotations

import importlib.util
import re
import shlex
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool():
    spec = importlib.util.spec_from_file_location(
        "readme_tables", ROOT / "tools" / "readme_tables.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


TOOL = _tool()


@pytest.fixture
def copy(tmp_path: Path) -> Path:
    """A copy of the README, the docs pages and every file their tables are made from, under
    ``tmp_path``."""
    sources = set()
    for page in TOOL.pages(ROOT):
        dst = tmp_path / page.relative_to(ROOT)
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(page, dst)
        for command in TOOL.REGION.findall(page.read_text()):
            sources |= {a.rpartition("=")[2] for a in shlex.split(command[0])[1:]}
    for source in sorted(sources):
        (tmp_path / source).parent.mkdir(parents=True, exist_ok=True)
        put = shutil.copytree if (ROOT / source).is_dir() else shutil.copy
        put(ROOT / source, tmp_path / source)
    return tmp_path


def test_the_shipped_pages_match_the_shipped_data(capsys):
    assert TOOL.main(["--check"]) == 0, capsys.readouterr().err


def test_every_page_has_regions_and_the_readme_its_headline():
    regions = {
        p.relative_to(ROOT).as_posix(): TOOL.REGION.findall(p.read_text()) for p in TOOL.pages(ROOT)
    }
    assert regions["README.md"], "the README's headline findings table is generated"
    assert sum(map(len, regions.values())) >= 10


@pytest.mark.parametrize(
    ("page", "command"),
    [("docs/stability.md", "robustness data/runs/robustness-mujoco"), ("README.md", "engines ")],
)
def test_an_edited_number_is_found_and_rebuilt(copy, capsys, page, command):
    path = copy / page
    text = path.read_text()
    start = text.index(f"<!-- table: {command}")
    row = text.index("\n| ", text.index("|---", start))  # the first data row of that region
    number = re.compile(r"\d+\.\d+").search(text, row)
    assert number is not None
    edited = number[0][:-1] + str((int(number[0][-1]) + 1) % 10)  # its last digit, changed
    path.write_text(text[: number.start()] + edited + text[number.end() :])

    assert TOOL.main(["--check", "--root", str(copy)]) == 1
    err = capsys.readouterr().err
    assert page in err and f"table `{command}" in err
    assert err.count("differs") == 1, err  # only the edited region, in only that page

    assert TOOL.main(["--write", "--root", str(copy)]) == 0
    assert path.read_text() == text
    assert TOOL.main(["--check", "--root", str(copy)]) == 0


def test_one_table_to_stdout(capsys):
    assert TOOL.main(["robustness", str(ROOT / "data" / "runs" / "robustness-mujoco")]) == 0
    out = capsys.readouterr().out
    assert out.startswith("| first failure | constant | constant-mean | constant-low |")
    assert "| inward push [N s] | 1.085 (0.890 to 1.270) |" in out  # the shipped run's mean


def test_an_unknown_table_is_one_line_and_exit_2(copy, capsys):
    page = copy / "docs" / "extra.md"
    page.write_text("<!-- table: nonsense data/runs/um-mujoco -->\n\n<!-- /table -->\n")
    assert TOOL.main(["--check", "--root", str(copy), str(page)]) == 2
    assert "unknown table 'nonsense'" in capsys.readouterr().err


def _anchors(page: Path) -> set[str]:
    """The anchors of a Markdown page's headings (Python-Markdown's and GitHub's slugs agree on
    these: words, spaces and hyphens)."""
    heads = re.findall(r"^#+ (.+)$", re.sub(r"```.*?```", "", page.read_text(), flags=re.S), re.M)
    return {re.sub(r"[-\s]+", "-", re.sub(r"[^\w\s-]", "", h).strip().lower()) for h in heads}


def test_the_readme_links_resolve():
    """Every relative link of the README names a file that exists, and an anchor its page has."""
    text = (ROOT / "README.md").read_text()
    links = re.findall(r"\]\(([^)\s]+)\)", text)
    assert len(links) > 10
    for link in links:
        if re.match(r"[a-z]+://", link):
            continue
        path, _, anchor = link.partition("#")
        target = ROOT / path if path else ROOT / "README.md"
        assert target.exists(), f"README.md links to a missing {path}"
        if anchor:
            assert anchor in _anchors(target), f"README.md links to a missing anchor {link}"


@pytest.mark.parametrize(
    ("verdicts", "expected"),
    [
        (["reproduced", "reproduced"], "yes: reproduced"),
        (["contradicted", "contradicted", "contradicted"], "yes: contradicted"),
        (["no material effect", "no material effect"], "yes: no material effect"),
        (["reproduced", "small effect"], "no"),
        (["inconclusive", "inconclusive"], "no"),
        (["no spread", "no spread"], "no"),
        (["contradicted", "reproduced"], "no"),
    ],
)
def test_a_finding_holds_only_on_one_decisive_verdict_everywhere(verdicts, expected):
    """A finding holds across model error when every model run gives it the same decisive verdict;
    agreeing on "inconclusive" or "no spread" decides nothing."""
    assert TOOL.held(verdicts) == expected
