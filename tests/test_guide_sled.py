"""docs/your-own-rig.md section 9 followed as written: its commands (the block after
`<!-- guide: sled -->`) and its scenario file (the toml block after it), in a folder holding a
copy of tests/packages/sled and the shipped examples, as the guide says. A guide whose command
fails, or whose run folder or export is missing, fails here."""
from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

from rthmt_mj.cli import main

ROOT = Path(__file__).resolve().parents[1]
GUIDE = ROOT / "docs" / "your-own-rig.md"


def _guide():
    doc = GUIDE.read_text()
    section = doc[doc.index("<!-- guide: sled -->"):]
    blocks = re.findall(r"```(\w+)\n(.*?)```", section, re.S)
    commands = [ln for ln in blocks[0][1].splitlines() if ln.strip()]
    decay = next(body for kind, body in blocks if kind == "toml")
    return commands, decay


def test_the_sled_guide_runs_as_written(tmp_path, monkeypatch, capsys):
    commands, decay = _guide()
    shutil.copytree(ROOT / "tests" / "packages" / "sled", tmp_path / "sled")
    monkeypatch.chdir(tmp_path)
    assert main(["examples", "."]) == 0
    (tmp_path / "sled_decay.toml").write_text(decay)
    # "the same with kind = "load_tracking"" (the guide's words)
    (tmp_path / "sled_load_tracking.toml").write_text(
        decay.replace('kind = "rthmt"', 'kind = "load_tracking"', 1))
    for line in commands:
        words = shlex.split(line)
        assert words[0] == "rthmt"
        capsys.readouterr()
        code = main(words[1:])
        out = capsys.readouterr()
        assert code == 0, f"{line}: exit {code}\n{out.out[-2000:]}{out.err[-2000:]}"
    for run in ("runs/decay", "runs/load_tracking"):
        summaries = list((tmp_path / run).rglob("summary.json"))
        assert summaries, f"{run}: no run folder"
    assert (tmp_path / "sled_twincat" / "RigPLC.plcproj").is_file()
