"""Studies as code (rthmt_mj/study, studies/registry.py): the registry, the stamp and its
staleness, the rendered blocks of README.md and docs/, and the fast studies run again: a doc
block that differs from what its study makes now fails here."""
import importlib.util
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from rthmt_mj.errors import EXIT_STUDY_STALE, RthmtError
from rthmt_mj.study import Study, blocks_in, load_result, registered, run_study, stale_reasons
from rthmt_mj.study.render import doc_files, render_file

ROOT = Path(__file__).resolve().parents[1]


def test_every_registered_study_is_importable_and_its_inputs_exist():
    studies = registered()
    names = [s.name for s in studies]
    assert len(names) == len(set(names))
    for s in studies:
        assert callable(s.function()), s.name
        for rel in (*s.inputs, *s.code):
            assert (ROOT / rel).exists(), f"{s.name}: {rel}"
        assert set(s.uses) <= set(names)


def _blocks():
    for path in doc_files(ROOT):
        for name, key, text, line in blocks_in(path):
            yield path, name, key, text, line


def test_every_block_names_a_registered_study_and_shows_its_committed_result():
    names = {s.name for s in registered()}
    found = list(_blocks())
    assert found, "README.md and docs/ render no study"
    for path, name, key, text, line in found:
        where = f"{path.relative_to(ROOT)}:{line}"
        assert name in names, f"{where}: no study {name}"
        result = load_result(name, ROOT)
        assert result is not None, f"{where}: no results/{name}/result.json"
        assert key in result["render"], f"{where}: {name} renders no {key}"
        rendered = result["render"][key]
        assert text == (rendered if rendered.endswith("\n") else rendered + "\n"), \
            f"{where}: differs from results/{name} (rthmt study render)"


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    """The fast studies run again now (into a scratch folder; the committed results stay)."""
    out = tmp_path_factory.mktemp("results")
    return {s.name: run_study(s, ROOT, out) for s in sorted(
        (s for s in registered() if s.fast), key=lambda s: len(s.uses))}


def test_the_fast_studies_give_what_the_docs_show(fresh):
    for path, name, key, text, line in _blocks():
        if name in fresh:
            rendered = fresh[name]["render"][key]
            assert text == (rendered if rendered.endswith("\n") else rendered + "\n"), (
                f"{path.relative_to(ROOT)}:{line}: {name}:{key} differs from what the study "
                "gives now: rthmt study run " + name)


def test_a_result_is_stamped_with_code_inputs_and_versions(fresh):
    stamp = fresh["regular_run"]["stamp"]
    assert len(stamp["commit"]) == 40 and isinstance(stamp["dirty"], bool)
    assert stamp["versions"]["numpy"] and stamp["versions"]["mujoco"]
    assert set(stamp["inputs"]) == set(next(s for s in registered()
                                            if s.name == "regular_run").inputs)


# -------------------------------------------------------------- the machinery on a toy
def _toy_checkout(tmp_path: Path) -> Path:
    (tmp_path / "studies").mkdir()
    (tmp_path / "studies" / "toy.py").write_text(
        "def run(out_dir):\n    return {'values': {'x': 1.5}, 'render': {'x': '1.5 m'}}\n")
    (tmp_path / "code").mkdir()
    (tmp_path / "code" / "model.py").write_text("K = 2\n")
    (tmp_path / "input.toml").write_text("a = 1\n")
    return tmp_path


def test_a_change_of_code_or_input_makes_a_result_stale(tmp_path, monkeypatch):
    root = _toy_checkout(tmp_path)
    toy = Study("toy", "studies.toy:run", "a toy", fast=True, inputs=("input.toml",),
                code=("code",))
    # the toy's module, loaded from the toy checkout under the name the study gives
    spec = importlib.util.spec_from_file_location("studies.toy", root / "studies" / "toy.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setitem(sys.modules, "studies.toy", module)
    result = run_study(toy, root)
    assert json.loads((root / "results" / "toy" / "result.json").read_text())["values"] == \
        {"x": 1.5}
    # not a git checkout: no commit, and nothing says dirty
    assert stale_reasons(toy, result, root) == []
    (root / "code" / "model.py").write_text("K = 3\n")
    assert any("code changed" in r for r in stale_reasons(toy, result, root))
    (root / "code" / "model.py").write_text("K = 2\n")
    (root / "input.toml").write_text("a = 2\n")
    assert stale_reasons(toy, result, root) == ["input input.toml changed"]
    assert stale_reasons(toy, None, root) == ["no result (never run)"]


def test_render_rewrites_only_the_marked_block_and_check_reports_it(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text("# Title\n\nbefore 7\n<!-- study:toy:x -->\nold\n<!-- /study -->\nafter 9\n")
    results = {"toy": {"render": {"x": "1.5 m"}}}
    problems = render_file(doc, results.get, check=True)
    assert [k for k, _ in problems] == ["differs"] and "doc.md:4" in problems[0][1]
    assert "old" in doc.read_text()  # --check writes nothing
    render_file(doc, results.get)
    assert doc.read_text() == ("# Title\n\nbefore 7\n<!-- study:toy:x -->\n1.5 m\n"
                               "<!-- /study -->\nafter 9\n")
    assert render_file(doc, results.get, check=True) == []
    assert [k for k, _ in render_file(doc, {}.get, check=True)] == ["missing"]


def test_an_unclosed_block_names_its_file_and_line(tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text("text\n\n<!-- study:toy:x -->\nnumbers\n")
    with pytest.raises(RthmtError, match=r"doc\.md:3: .*without its <!-- /study -->"):
        blocks_in(doc)


def test_study_check_exits_9_on_a_stale_result_and_0_when_clean(tmp_path):
    """`rthmt study check` on a copy of the checkout: clean as committed (or it names what is
    stale), and stale (exit 9) after an input of a study changed."""
    copy = tmp_path / "repo"
    ignore = shutil.ignore_patterns(".git", "__pycache__", "*.egg-info", "*.parquet")
    for rel in ("studies", "results", "docs", "rthmt_mj", "tests/reference"):
        shutil.copytree(ROOT / rel, copy / rel, ignore=ignore)
    shutil.copy(ROOT / "README.md", copy / "README.md")
    script = ("import sys; from rthmt_mj.cli import main; sys.exit(main(['study', 'check']))")
    run = lambda: subprocess.run([sys.executable, "-c", script], cwd=copy,  # noqa: E731
                                 capture_output=True, text=True)
    first = run()
    assert first.returncode in (0, EXIT_STUDY_STALE), first.stderr
    toml = copy / "rthmt_mj" / "scenarios" / "rthmt_regular.toml"
    toml.write_text(toml.read_text() + "\n# changed\n")
    second = run()
    assert second.returncode == EXIT_STUDY_STALE
    line = next(x for x in second.stdout.splitlines() if x.startswith("regular_run: stale"))
    assert "input rthmt_mj/scenarios/rthmt_regular.toml changed" in line
