"""The README is a user's page and the docs' links hold: at most 250 lines, the two set-up
commands as they are, no dates, no before -> after, no machine load; every relative link of
README.md and docs/ points at a file that exists; a number with a unit sits inside a rendered block, in
the README and in every page of docs/ but the exempt ones (EXEMPT, each with its reason); a
definition a page gives is listed in DEFINITIONS with its reason. The lab notebook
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
    text = README.read_text(encoding="utf-8")
    prose = _outside_blocks(text)
    prose = re.sub(r"```.*?```", "", prose, flags=re.S)  # commands
    found = re.findall(r"\b\d+(?:\.\d+)?\s*(?:ms|%|Hz|1/s|x real time)\b", prose)
    assert found == []
    # every unit the docs' check knows, but the two thesis cases the README's scenarios are
    definitions = {"15 kg": "the thesis' carriage of the regular run (8.1.2, table 5.1)",
                   "2 kg": "the thesis' light carriage of 8.1.2, the `instability` scenario"}
    assert [n for n in numbers_outside_blocks(text) if n.split(": ", 1)[1] not in definitions] == []


# the explanation pages whose every table is rendered from a study (issue 30)
RENDERED_DOCS = [ROOT / "docs" / "explanation" / name for name in
                 ("actuation.md", "compensation.md", "design-check.md", "optical-tracking.md")]
NOTEBOOK = ROOT / "docs" / "notebook" / "lab-notebook.md"
# a number with the unit of a result or a parameter: outside a block a parameter is named by
# its key (its value is in a doc_keys block), a result comes from its study
UNITS = r"(?:ms|s|%|Hz|1/s|/s|kg|N|N/m|N s/m|kN|MN|dB|deg|J|m|mm|µm|m/s|x real time)"
NUMBER_WITH_UNIT = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:e[+-]?\d+)?\s*" + UNITS + r"(?![\w/])")


def _prose(text: str) -> str:
    """The text without its rendered blocks, code blocks and code spans (line numbers kept)."""
    prose = BLOCK.sub(lambda m: "\n" * m.group(0).count("\n"), text)
    prose = re.sub(r"```.*?```", lambda m: "\n" * m.group(0).count("\n"), prose, flags=re.S)
    prose = re.sub(r"^    .*$", "", prose, flags=re.M)  # indented code
    return re.sub(r"`[^`\n]*`", "", prose)


def numbers_outside_blocks(text: str) -> list[str]:
    """The numbers with a unit outside the rendered blocks, code blocks and code spans (a
    command or a key's name is an input), with their line."""
    prose = _prose(text)
    return [f"line {prose.count(chr(10), 0, m.start()) + 1}: {m.group(0)}"
            for m in NUMBER_WITH_UNIT.finditer(prose)]


def test_the_number_check_sees_a_typed_number():
    page = ("a\n<!-- study:x:y -->\n| 6.51 kg |\n<!-- /study -->\nJ1 is 32.5 ms, `--set a=2 s`\n"
            "```\n0.3 m\n```\nat 5 % and 1e-3 N/m, thesis 8.1.2 and 2-DOF, 3 kg\n")
    assert numbers_outside_blocks(page) == ["line 5: 32.5 ms", "line 9: 5 %",
                                            "line 9: 1e-3 N/m", "line 9: 3 kg"]


# every page of docs/ is either checked for typed numbers or exempt, with the reason beside it
DOCS = ROOT / "docs"
EXEMPT = {
    "reference/rig-facts.md": "the thesis' facts, each with its section: the reference itself",
    "appendix-c-changes.md": "the listing's constants and the thesis' facts beside each change, "
                             "each with its line (the table's thesis column)",
    "notebook/lab-notebook.md": "the dated record: its entries keep their dates and numbers",
}
# a number a checked page may type: a definition it gives (a test package, a thesis case, a
# bound or default of the code, a test's construction), not a result; "400 s" is the end of
# "86 400 s"
DEFINITIONS = {
    "reference/rig-packages.md": {"10 kg": "the hand-changed package of tests/test_rig_packages.py"},
    "explanation/stability.md": {
        "2 kg": "the thesis' light carriage of 8.1.2, the `instability` scenario's definition",
        "15 %": "the model's acceptance, VALIDATION.md L-08/L-09",
        "25 kg": "the sled of tests/packages/sled, its definition",
        "120 N/m": "the sled's coil, its definition",
        "0.2 s": "the kicked probe's gap between its pushes (map.kick_gap_s), its definition",
        "24 s": "the sled map's probe length (studies/sled_map.toml), its definition",
        "3 mm": "the sled map's K amplitude (studies/sled_map.toml), its definition",
        "0.1 m": "the thesis map's K amplitude (map.stiffness_amplitude_full_m), its definition"},
    "tutorials/first-run.md": {"2 kg": "the thesis' light carriage of 8.1.2 (the scenario)"},
    "bridge.md": {"2 Hz": "the frequency the statement is about, not a measured number"},
    "your-own-rig.md": {
        "25 kg": "the sled of tests/packages/sled", "40 kg": "the gantry of tests/packages/gantry",
        "150 N/m": "the gantry's x coil", "90 N/m": "the gantry's y coil",
        "0.3 m": "the gantry's x stroke limit", "0.25 m": "the gantry's y stroke limit"},
    "reference/exit-codes.md": {
        "400 s": "the loader's bound on duration_s (86 400 s)", "0.1 s": "the bound on cycle_s",
        "1 s": "the bound on link times", "2 s": "the ADS server's first-request timeout",
        "10 s": "the ADS server's silence timeout", "4 ms": "the test client's period",
        "20 s": "the fuzz test's time bound per mutant"},
    "reference/cli.md": {
        "200 Hz": "the viewer's series rate", "50 Hz": "the viewer's 3D scene rate",
        "25 Hz": "the viewer's lines rate", "1 ms": "the PLC cycle [6.2.6]",
        "1 s": "the Parquet part's model-time period", "0.5 s": "the part's wall-time period"},
    "reference/criteria.md": {
        "200 ms": "J1's search window, its definition", "20 Hz": "the ring's filter [6.2.7]",
        "100 Hz": "the ring's sampling [6.2.7]", "20 s": "the j1_leads study's run length",
        "150 ms": "a synthetic test delay", "300 ms": "a synthetic delay outside the window",
        "10 %": "a synthetic surge error"},
    "plc-language.md": {"127ms": "an ST literal of the example", "10 ms": "the watchdog's floor"},
    "explanation/fem-accuracy.md": {
        "1000 m": "the deck family's depths", "100 s": "the periods compared (1-100 s)",
        "5 m": "the surge amplitudes compared", "0.5 %": "MoorDyn's convergence bound and the "
        "fairlead accuracy target", "0.5 deg": "MoorDyn's convergence bound in phase",
        "1 %": "the initial-condition bound", "3 %": "the |K| target", "3 deg": "the phase target"},
    "explanation/in-water.md": {
        "25 Hz": "the tracker's frame rate of the scenarios (tracking.rate_hz's value)",
        "0.12 m": "the in-water decay's pull, the scenario's definition",
        "40 s": "the decay scenario's duration, the study's definition",
        "120 s": "rthmt_in_water's duration, the study's definition",
        "4 s": "the force concept's short run, the study's definition",
        "0.30 m": "the hooks' height above the pitch axis, rigs/README.md's geometry",
        "5 Hz": "FB_PoseFilter's low-pass, the listing's"},
}
CHECKED_DOCS = [p for p in sorted(DOCS.rglob("*.md"))
                if p.relative_to(DOCS).as_posix() not in EXEMPT]


def test_every_page_is_checked_or_exempt_with_a_reason():
    names = {p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md")}
    assert set(EXEMPT) <= names, "an exemption for a page that does not exist"
    assert set(DEFINITIONS) <= names - set(EXEMPT)
    for name, allowed in DEFINITIONS.items():  # no allowance outlives its number
        typed = {n.split(": ", 1)[1] for n in numbers_outside_blocks((DOCS / name).read_text())}
        assert set(allowed) <= typed, f"{name}: {set(allowed) - typed} no longer typed"
    for name in ("explanation/validation-notes.md", "explanation/benchmarks.md",
                 "reference/rig-packages.md", "explanation/physics-and-choices.md",
                 "twincat-import.md", *(f"explanation/{p.name}" for p in RENDERED_DOCS)):
        assert name in names and name not in EXEMPT, name


@pytest.mark.parametrize("doc", CHECKED_DOCS, ids=lambda p: p.relative_to(DOCS).as_posix())
def test_no_result_number_outside_a_rendered_block_in_the_docs(doc):
    """No number with a unit, no date and no before -> after outside the marked blocks: a
    result is rendered by `rthmt study render` from its study (studies/registry.py) or kept,
    with its date, in the lab notebook; a parameter is named by its key; a definition the page
    gives is listed in DEFINITIONS with its reason."""
    text = doc.read_text(encoding="utf-8")
    allowed = DEFINITIONS.get(doc.relative_to(DOCS).as_posix(), {})
    typed = [n for n in numbers_outside_blocks(text) if n.split(": ", 1)[1] not in allowed]
    assert typed == []
    prose = _prose(text)  # a diagram's arrows in a code block are not a before -> after
    assert not re.search(r"\b20\d\d-\d\d-\d\d\b", prose), "a date"
    assert "→" not in prose and " -> " not in prose, "a before -> after"


@pytest.mark.parametrize("doc", RENDERED_DOCS, ids=lambda p: p.name)
def test_the_explanation_pages_with_tables_render_them(doc):
    assert "<!-- study:" in doc.read_text(encoding="utf-8"), \
        "no rendered block: where do its numbers come from?"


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
