"""Rig packages (issue 16): rigs/NAME/rig.toml, `rthmt rig new`, `rthmt rig check`, and a
package of one's own changed by hand running RTHMT."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

from rthmt_mj.errors import ConfigError
from rthmt_mj.rig_check import check_package
from rthmt_mj.rig.new import new_package
from rthmt_mj.rig.package import RIGS_DIR, load_package, shipped_names
from rthmt_mj.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "rthmt_mj.cli", *args], capture_output=True,
                          text=True, cwd=cwd)


def edit(path: Path, old: str, new: str, count: int = 1) -> None:
    text = path.read_text()
    assert text.count(old) >= count, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new))


def test_the_shipped_packages_load_and_pass_rig_check():
    assert shipped_names() == ["2dof", "cable", "dry", "force", "hull"]
    for name in shipped_names():
        p = load_package(RIGS_DIR / name)
        assert p.dof == (2 if name == "2dof" else 1)
        assert check_package(RIGS_DIR / name) == [], name


def test_scenarios_name_a_package_or_the_old_model(tmp_path):
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "rthmt_in_water.toml")
    assert Path(s.rig.package) == RIGS_DIR / "hull" and s.rig.model == "hull_in_water.xml"
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "decay.toml")
    assert Path(s.rig.package) == RIGS_DIR / "dry"
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml", ['rig.package="2dof"'])
    assert s.kind == "rthmt_2dof"  # the one kind rthmt, on the 2-DOF package
    # a path against the scenario file's folder
    new_package("mine", "dry", cwd=tmp_path)
    (tmp_path / "s.toml").write_text('kind = "rthmt"\n[rig]\npackage = "mine"\n')
    assert Path(load_scenario(tmp_path / "s.toml").rig.package) == tmp_path / "mine"
    (tmp_path / "old.toml").write_text('kind = "rthmt"\n[rig]\nmodel = "my_rig.xml"\n')
    with pytest.raises(ConfigError, match=r"old.toml: key 'rig.model'.*rig.package"):
        load_scenario(tmp_path / "old.toml")
    (tmp_path / "none.toml").write_text('kind = "rthmt"\n[rig]\npackage = "nowhere"\n')
    with pytest.raises(ConfigError, match=r"none.toml: key 'rig.package': no rig package"):
        load_scenario(tmp_path / "none.toml")
    (tmp_path / "both.toml").write_text('[rig]\npackage = "hull"\nmodel = "rig.xml"\n')
    with pytest.raises(ConfigError, match=r"key 'rig.model': .*own model"):
        load_scenario(tmp_path / "both.toml")


def test_bad_package_input_is_one_line_naming_rig_toml_and_the_key(tmp_path):
    folder = new_package("bad", "dry", cwd=tmp_path)
    edit(folder / "rig.toml", "side = -1", "side = 2")
    (tmp_path / "s.toml").write_text('kind = "rthmt"\n[rig]\npackage = "bad"\n')
    r = cli("run", str(tmp_path / "s.toml"), "--out", str(tmp_path / "run"))
    assert r.returncode == 2
    line, = r.stderr.strip().splitlines()
    assert f"{folder / 'rig.toml'}: key 'drives[0].side': expected -1 or 1" in line
    assert not (tmp_path / "run").exists()


def test_rig_check_cli_prints_each_problem_and_exits_2(tmp_path):
    folder = new_package("broken", "dry", cwd=tmp_path)
    edit(folder / "rig.toml", 'fem_time = "MAIN.HlATime"', 'fem_time = "MAIN.NoClock"')
    edit(folder / "rig.toml", 'trip = "GVL.bTrip"', 'trip = "GVL.bTripped"')
    r = cli("rig", "check", str(folder))
    assert r.returncode == 2
    lines = r.stdout.strip().splitlines()
    assert len(lines) == 2 and all(str(folder / "rig.toml") in line for line in lines), lines
    assert "Traceback" not in r.stderr


def test_rig_new_copies_model_plc_and_io_map(tmp_path):
    r = cli("rig", "new", "mine", "--from", "dry", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    p = load_package(tmp_path / "mine")
    assert p.name == "mine"
    for path in (p.model, p.plc_sources, p.io_map):
        assert tmp_path / "mine" in path.parents
    assert (tmp_path / "mine" / "model" / "common" / "rig_defaults.xml").is_file()
    r = cli("rig", "new", "mine", "--from", "dry", cwd=tmp_path)
    assert r.returncode == 2 and "already exists" in r.stderr


def one_drive_rig(tmp_path) -> Path:
    """The dry rig made a lab's own and changed by hand: a 10 kg carriage, ONE spring and
    ONE drive (the mooring drive; no environmental drive), other I/O names on both sides
    (the twin's signals and a PLC variable)."""
    folder = new_package("one_drive", "dry", cwd=tmp_path)
    toml, io = folder / "rig.toml", folder / "plc" / "rig_io.toml"
    # the model: the right drive, its spring and their sensors taken out
    xml = folder / "model" / "rig.xml"
    text = xml.read_text()
    text = re.sub(r'\s*<body name="drive_right".*?</body>', "", text, flags=re.S)
    text = re.sub(r'\s*<spatial name="spring_right".*?</spatial>', "", text, flags=re.S)
    text = re.sub(r'\s*<general name="drive_right_motor"[^>]*/>', "", text, flags=re.S)
    text = re.sub(r'\s*<(jointpos|tendonpos) name="(drive_right_position|spring_right_length)"'
                  r'[^>]*/>', "", text)
    xml.write_text(text.replace('qpos="0 0 0"', 'qpos="0 0"'))
    # the package: one drive, its signals renamed, the carriage 10 kg
    text = toml.read_text()
    text = re.sub(r'\[\[drives\]\]\nname = "right".*?(?=\n# the coupled)', "", text, flags=re.S)
    for old, new in (("ctrl_word_left", "moor_ctrl"), ("target_left_counts", "moor_target"),
                     ("wStatusWord1", "moor_status"), ("diPosActualValue1", "moor_position"),
                     ("diVelActualValue1", "moor_velocity"), ("VenstreKraftring", "moor_ring"),
                     ("LM10", "rail_counts")):
        text = text.replace(f'"{old}"', f'"{new}"')
    # the second spring's constants go: the PLC holds no right spring (below)
    text = re.sub(r'\[\[constants\]\]\nsymbol = "SurgeForce.spring(stiff|Offset)2"\nkey = "[^"]+"\n',
                  "", text)
    # one tension spring cannot be balanced by another: it hangs nearly slack at home (2 mm
    # pre-elongation, 0.1 N, well inside static friction) and the drive pulls on it
    toml.write_text(text + '\n[defaults.rig]\ncarriage_mass_kg = 10.0\n'
                    'spring_preelongation_m = 0.002\n')
    # the I/O map: the right drive's lines out, the left's renamed, a PLC variable renamed
    text = io.read_text()
    text = "\n".join(line for line in text.splitlines()
                     if not re.search(r"Value2|Word2|HoyreKraftring|ctrl_word_right", line))
    for old, new in (("ctrl_word_left", "moor_ctrl"), ("target_left_counts", "moor_target"),
                     ('"wStatusWord1"', '"moor_status"'), ('"diPosActualValue1"', '"moor_position"'),
                     ('"diVelActualValue1"', '"moor_velocity"'),
                     ('"SurgeForce.VenstreKraftring" = "VenstreKraftring"',
                      '"SurgeForce.RingMooring" = "moor_ring"'),
                     ('= "LM10"', '= "rail_counts"')):
        text = text.replace(old, new)
    io.write_text(text + "\n")
    # the PLC: no right spring (its stiffness 0, its offset not calibrated against a ring
    # that is not there), the left ring's variable renamed
    st = folder / "plc" / "SurgeForce.st"
    edit(st, "springstiff2 : LREAL := 60.9;", "springstiff2 : LREAL := 0.0;")
    edit(st, "    springOffset2 := HoyreKraftring / springstiff2 - x2;",
         "    IF springstiff2 > 0 THEN\n        springOffset2 := HoyreKraftring / springstiff2 - x2;\n"
         "    END_IF")
    edit(st, "VenstreKraftring", "RingMooring", count=3)
    return folder


def test_a_hand_changed_package_passes_rig_check_and_runs_rthmt(tmp_path):
    folder = one_drive_rig(tmp_path)
    p = load_package(folder)
    assert len(p.drives) == 1 and p.drives[0].signals["ring"] == "moor_ring"
    r = cli("rig", "check", str(folder))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "passes" in r.stdout
    # RTHMT on it: pulled out 5 cm under the FEM's mooring and let go (no waves: there is
    # no environmental drive)
    (tmp_path / "s.toml").write_text(
        'kind = "rthmt"\nduration_s = 5.0\n[rig]\npackage = "one_drive"\n'
        '[rthmt]\nwaves = "none"\nrampstep_cycles = 500\ndecay_release_m = 0.05\n'
        'decay_pull_s = 1.0\n[drive]\ntuning = "rthmt"\n')
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.run import run_file

    path, summary = run_file(tmp_path / "s.toml", out_dir=tmp_path / "runs", report=False)
    assert summary["outcome"] == "completed", summary
    assert summary["scenario"]["rig"]["carriage_mass_kg"] == 10.0  # the package's default
    assert summary["metrics"]["fem_steps"] > 500
    t = read_timeseries(path).to_pydict()
    # one spring: the right one records nothing; the mooring drive carries the FEM's force
    assert max(abs(x) for x in t["spring_right_n"]) == 0.0
    assert max(abs(x) for x in t["surge_m"]) > 0.04  # pulled out
    pairs = [(c, a) for ts, c, a in zip(t["t_s"], t["force_command_n"], t["force_achieved_n"])
             if ts >= 1.0]
    assert max(abs(c) for c, _ in pairs) > 2.0
    rms = (sum((c - a) ** 2 for c, a in pairs) / len(pairs)) ** 0.5
    assert rms < 0.5  # 0.28 N when written (2026-12-17): the spring tracks the command


@pytest.mark.parametrize("break_it, expected", [
    (lambda f: edit(f / "rig.toml", 'joint = "carriage_slide"', 'joint = "carriage_glide"'),
     r"rig.toml: key 'coupled\[0\].joint': no joint 'carriage_glide' in rig.xml"),
    (lambda f: edit(f / "plc" / "rig_io.toml", '"ReadSurgePos.LM10"', '"ReadSurgePos.LM11"'),
     r"rig_io.toml: key 'inputs.ReadSurgePos.LM11': no PLC variable 'ReadSurgePos.LM11'"),
    (lambda f: edit(f / "plc" / "rig_io.toml", '"SurgeForce.HoyreKraftring" = "HoyreKraftring"',
                    '"SurgeForce.HoyreKraftring" = "wStatusWord2"'),
     r"rig_io.toml: key 'inputs.SurgeForce.HoyreKraftring': SurgeForce.HoyreKraftring is REAL, "
     r"the twin's signal needs an integer type"),
    (lambda f: edit(f / "rig.toml", 'fem_time = "MAIN.HlATime"', 'fem_time = "MAIN.HlaClock"'),
     r"rig.toml: key 'link.fem_time': no PLC variable 'MAIN.HlaClock'"),
    (lambda f: edit(f / "rig.toml", 'to_fem = "MAIN.LRealFromPLC"', 'to_fem = "GVL.bTrip"'),
     r"rig.toml: key 'coupled\[0\].to_fem': GVL.bTrip is BOOL, the twin's signal needs REAL"),
    (lambda f: edit(f / "plc" / "rig_io.toml", '"DriveCommandsLeft.diPosControlValue1" = "target_left_counts"\n', ""),
     r"rig.toml: key 'drives\[0\].target': signal 'target_left_counts' is not in the I/O map"),
])
def test_rig_check_names_each_kind_of_broken_package(tmp_path, break_it, expected):
    folder = new_package("broken", "dry", cwd=tmp_path)
    break_it(folder)
    lines = check_package(folder)
    assert len(lines) == 1, lines
    assert re.search(expected, lines[0]), lines[0]
    assert str(folder) in lines[0]
