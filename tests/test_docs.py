"""The README is a user's page and the docs' links hold: at most 250 lines, the two set-up
commands as they are, no dates, no before -> after, no machine load; every relative link of
README.md and docs/ points at a file that exists; a rendered number sits inside a block."""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
COMMANDS = (
    "python3 -m venv .venv && . .venv/bin/activate && pip install -e . && rthmt run rthmt_regular",
    ". .venv/bin/activate && pip install -e '.[test]' && python -m pytest -q tests",
)
BLOCK = re.compile(r"<!-- study:[^>]+-->\n.*?<!-- /study -->", re.S)


def _outside_blocks(text: str) -> str:
    return BLOCK.sub("", text)


def test_the_readme_is_a_users_page():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 250
    for command in COMMANDS:
        assert command in text
    prose = _outside_blocks(text)
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", prose), "a date in the README"
    assert "→" not in prose and " -> " not in prose.replace("desired -> command", ""), \
        "a before -> after in the README"
    assert not re.search(r"\bload (average|\d)", prose), "machine load in the README"


def test_no_result_number_outside_a_rendered_block_in_the_readme():
    """Results (ms, %, kg, Hz, 1/s, x real time) of the README come from studies: outside the
    marked blocks only inputs and commands carry numbers."""
    prose = _outside_blocks(README.read_text(encoding="utf-8"))
    prose = re.sub(r"```.*?```", "", prose, flags=re.S)  # commands
    found = re.findall(r"\b\d+(?:\.\d+)?\s*(?:ms|%|Hz|1/s|x real time)\b", prose)
    assert found == []


def test_every_relative_link_resolves():
    bad = []
    for md in [README, *sorted((ROOT / "docs").rglob("*.md"))]:
        for m in re.finditer(r"\]\(([^)#\s]+)(#[^)]*)?\)", md.read_text(encoding="utf-8")):
            target = m.group(1)
            if "://" in target or target.startswith("mailto:"):
                continue
            if not (md.parent / target).exists():
                bad.append(f"{md.relative_to(ROOT)}: {target}")
    assert bad == []
