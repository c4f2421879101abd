"""The documentation site (mkdocs.yml, docs/): it builds strict, holds its pages, figures and search
index, fails on a broken link, and its generated pages (tools/docs_pages.py) are current."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
MKDOCS = Path(sys.executable).parent / "mkdocs"
ENV = {"NO_MKDOCS_2_WARNING": "1", "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
PAGES = ("index.html", "getting-started/index.html", "tutorials/figures/index.html", "reference/config/index.html")


def build(config: Path, site: Path) -> subprocess.CompletedProcess:
    cmd = [str(MKDOCS), "build", "--strict", "-f", str(config), "-d", str(site)]
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    done = build(ROOT / "mkdocs.yml", out)
    assert done.returncode == 0, done.stderr[-3000:]
    return out


def test_the_site_holds_the_home_a_tutorial_the_config_reference_and_the_zoo(site):
    assert [p for p in (*PAGES, "results/zoo/index.html") if not (site / p).is_file()] == []
    zoo = (site / "results/zoo/index.html").read_text()
    assert "agent/agent_commanded_distilled_seed0" in zoo and "hold_fast/hold_fast_seed4" in zoo
    assert "agent.batch_size" in (site / "reference/config/index.html").read_text()


def test_the_site_shows_the_figures_the_paper_comparison_and_the_api(site):
    assert (site / "figures/fig8_settling_time.png").stat().st_size > 10_000
    assert (site / "figures/yaw_hold_turn.gif").is_file()
    comparison = (site / "results/paper_comparison/index.html").read_text()
    assert "Fig 7: time to target" in comparison  # the generated table, included, not a link
    api = (site / "reference/api/index.html").read_text()
    assert "FishSimulator" in api and "validation_score" in api  # rendered from the docstrings
    assert not (site / "runs").joinpath("hold_fast").exists()  # the shipped runs stay out of the site


def test_the_site_has_a_search_index_of_its_pages(site):
    index = json.loads((site / "search/search_index.json").read_text())
    text = " ".join(doc["text"] for doc in index["docs"])
    assert "distill.teacher" in text and "SLURM" in text


def test_a_broken_link_fails_the_build(tmp_path):
    """The same config on a copy of the pages with one link to a page that does not exist."""
    docs = tmp_path / "docs"
    shutil.copytree(ROOT / "docs", docs, ignore=shutil.ignore_patterns("runs", "*.pdf", "tables"))
    (docs / "index.md").write_text((docs / "index.md").read_text() + "\n[gone](tutorials/gone.md)\n")
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text())
    config["docs_dir"] = str(docs)
    (tmp_path / "mkdocs.yml").write_text(yaml.safe_dump(config))
    done = build(tmp_path / "mkdocs.yml", tmp_path / "site")
    assert done.returncode != 0 and "gone.md" in done.stderr


def test_the_generated_pages_are_current():
    """A run shipped, a card changed or a command's --help changed without regenerating the zoo or
    the CLI reference fails here, naming the page."""
    done = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "docs_pages.py"), "--check"], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr


def test_the_hand_written_pages_name_no_issue_and_no_date():
    """The docs say what the software does, not when: no "issue N" and no ISO date in the README or
    a hand-written page (the changelog, the shipped runs, the figures' and mutants' generated
    files, and pages whose first line says they are generated, keep theirs)."""
    pattern = re.compile(r"issue [0-9]+|20[0-9]{2}-[0-9]{2}-[0-9]{2}", re.IGNORECASE)
    skipped = ("runs", "figures", "mutants")
    pages = [ROOT / "README.md"] + [
        p
        for p in (ROOT / "docs").rglob("*")
        if p.suffix in (".md", ".csv", ".json", ".yaml") and p.relative_to(ROOT / "docs").parts[0] not in skipped
    ]
    hand_written = [p for p in pages if "generated" not in _first_line(p.read_text())]
    assert len(hand_written) > 20  # the pages were read
    found = [
        f"{p.relative_to(ROOT)}:{n}"
        for p in hand_written
        for n, line in enumerate(p.read_text().splitlines(), 1)
        if pattern.search(line)
    ]
    assert found == []


def _first_line(text: str) -> str:
    """A page's first line after its front matter (`---` ... `---`, which mkdocs reads first)."""
    lines = text.splitlines()
    if lines and lines[0] == "---":
        lines = lines[lines.index("---", 1) + 1 :]
    return lines[0] if lines else ""
