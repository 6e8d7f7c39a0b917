"""The README is a user's page and the docs' links hold: at most 250 lines, the two set-up
commands as they are, no dates, no before -> after, no machine load; every relative link of
README.md and docs/ points at a file that exists; a rendered number sits inside a block, in
the README and in the explanation pages whose tables are studies. The lab notebook
(docs/notebook/) is the dated record: its entries keep their dates and numbers, and it says so
at its top."""
import re
from pathlib import Path

import pytest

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


# the explanation pages whose every table is rendered from a study (issue 30)
RENDERED_DOCS = [ROOT / "docs" / "explanation" / name for name in
                 ("actuation.md", "compensation.md", "design-check.md", "optical-tracking.md")]
NOTEBOOK = ROOT / "docs" / "notebook" / "lab-notebook.md"
# a number with the unit of a result or a parameter: outside a block a parameter is named by
# its key (its value is in a doc_keys block), a result comes from its study
UNITS = r"(?:ms|s|%|Hz|1/s|/s|kg|N|N/m|N s/m|kN|MN|dB|deg|J|m|mm|µm|m/s|x real time)"
NUMBER_WITH_UNIT = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:e[+-]?\d+)?\s*" + UNITS + r"(?![\w/])")


def numbers_outside_blocks(text: str) -> list[str]:
    """The numbers with a unit outside the rendered blocks, code blocks and code spans (a
    command or a key's name is an input), with their line."""
    prose = BLOCK.sub(lambda m: "\n" * m.group(0).count("\n"), text)
    prose = re.sub(r"```.*?```", lambda m: "\n" * m.group(0).count("\n"), prose, flags=re.S)
    prose = re.sub(r"^    .*$", "", prose, flags=re.M)  # indented code
    prose = re.sub(r"`[^`\n]*`", "", prose)
    return [f"line {prose.count(chr(10), 0, m.start()) + 1}: {m.group(0)}"
            for m in NUMBER_WITH_UNIT.finditer(prose)]


def test_the_number_check_sees_a_typed_number():
    page = ("a\n<!-- study:x:y -->\n| 6.51 kg |\n<!-- /study -->\nJ1 is 32.5 ms, `--set a=2 s`\n"
            "```\n0.3 m\n```\nat 5 % and 1e-3 N/m, thesis 8.1.2 and 2-DOF, 3 kg\n")
    assert numbers_outside_blocks(page) == ["line 5: 32.5 ms", "line 9: 5 %",
                                            "line 9: 1e-3 N/m", "line 9: 3 kg"]


@pytest.mark.parametrize("doc", RENDERED_DOCS, ids=lambda p: p.name)
def test_no_result_number_outside_a_rendered_block_in_the_explanation(doc):
    """No number with a unit, no date and no before -> after outside the marked blocks: the
    page's tables are rendered by `rthmt study render` from their studies (studies/registry.py),
    a parameter is named by its key."""
    text = doc.read_text(encoding="utf-8")
    assert numbers_outside_blocks(text) == []
    prose = _outside_blocks(text)
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", prose), "a date"
    assert "→" not in prose and " -> " not in prose, "a before -> after"
    assert "<!-- study:" in text, "no rendered block: where do its numbers come from?"


def test_the_notebook_says_it_is_the_dated_record():
    head = NOTEBOOK.read_text(encoding="utf-8")[:600]
    assert "(historical)" in head and "not maintained" in head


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
