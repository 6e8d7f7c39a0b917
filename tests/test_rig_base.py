"""A package written as its differences from a base (rigs/hull = rigs/dry on a hull), copied
with `rig new`, and loaded once however many rooms ask for it."""
import dataclasses

import pytest

from rthmt_mj.errors import RthmtError
from rthmt_mj.rig import package as P
from rthmt_mj.rig.new import new_package
from rthmt_mj.scenario import load_scenario
from rthmt_mj.rig.package import RIGS_DIR
from rthmt_mj.shipped import SCENARIOS_DIR


def _write(folder, text):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "rig.toml").write_text(text)
    return folder


def test_differences_merge_over_the_base_table_by_table_and_entry_by_entry(tmp_path):
    dry = P.load_package(RIGS_DIR / "dry")
    mine = P.load_package(_write(tmp_path / "mine", f'base = "{RIGS_DIR / "dry"}"\n'
                                 'name = "mine"\n[[coupled]]\nencoder = "LM11"\n'
                                 '[trip_causes]\n5 = "my carriage beyond its range"\n'))
    assert mine.coupled[0].encoder == "LM11"
    assert mine.coupled[0].joint == dry.coupled[0].joint  # the entry's other keys: the base's
    assert mine.trip_causes[5] == "my carriage beyond its range"
    assert mine.trip_causes[1] == dry.trip_causes[1]
    assert mine.model == dry.model and mine.plc_sources == dry.plc_sources  # base's paths
    assert dataclasses.replace(mine, folder=dry.folder, name=dry.name, coupled=dry.coupled,
                               trip_causes=dry.trip_causes) == dry


def test_the_shipped_hull_is_the_dry_rig_on_a_hull():
    hull, dry = P.load_package(RIGS_DIR / "hull"), P.load_package(RIGS_DIR / "dry")
    assert (hull.floater, hull.model.name, hull.coupled[0].joint) == (
        "hull", "hull_in_water.xml", "hull_surge")
    assert hull.drives == dry.drives and hull.plc_sources == dry.plc_sources
    assert hull.defaults["actuation"]["force_ki_per_s"] == 6.9


def test_a_base_with_differences_refuses_a_concept_and_a_loop(tmp_path):
    with pytest.raises(RthmtError, match="actuation"):
        P.load_package(_write(tmp_path / "a", f'base = "{RIGS_DIR / "dry"}"\nname = "a"\n'
                              'floater = "carriage"\nactuation = "force"\n'))
    _write(tmp_path / "x", 'base = "../y"\nname = "x"\nfloater = "carriage"\n')
    _write(tmp_path / "y", 'base = "../x"\nname = "y"\nfloater = "carriage"\n')
    with pytest.raises(RthmtError, match="own base"):
        P.load_package(tmp_path / "x")


def test_rig_new_from_the_hull_copies_its_base_and_its_model(tmp_path):
    folder = new_package("myhull", "hull", cwd=tmp_path)
    copy, hull = P.load_package(folder), P.load_package(RIGS_DIR / "hull")
    assert (folder / "base" / "rig.toml").is_file()
    assert copy.model == folder / "model" / "hull_in_water.xml"
    assert (folder / "model" / "common" / "rig_defaults.xml").is_file()
    # the hull's own ST (its motion chain) copied beside its base's
    assert copy.plc_sources == folder / "base" / "plc"
    assert copy.extra_sources == (folder / "plc",)
    assert sorted(f.name for f in (folder / "plc").glob("*.st")) == sorted(
        f.name for f in hull.extra_sources[0].glob("*.st"))
    assert dataclasses.replace(copy, folder=hull.folder, name=hull.name, model=hull.model,
                               plc_sources=hull.plc_sources, io_map=hull.io_map,
                               extra_sources=hull.extra_sources) == hull


def test_a_scenario_reads_its_package_files_once(monkeypatch):
    reads = []
    real = P.read_toml
    monkeypatch.setattr(P, "read_toml", lambda path, *a, **k: reads.append(path) or
                        real(path, *a, **k))
    monkeypatch.setattr(P, "_LOADED", {})
    s = load_scenario(SCENARIOS_DIR / "rthmt_in_water.toml")
    for _ in range(10):  # every room that asks
        P.package_of(s.rig)
    # hull and its base dry: each parsed to load it and once to note the files it depends on
    assert sorted(str(r) for r in reads) == sorted(
        [str(RIGS_DIR / "hull" / "rig.toml")] * 2 + [str(RIGS_DIR / "dry" / "rig.toml")] * 2)


def test_an_edited_package_is_read_again(tmp_path):
    folder = _write(tmp_path / "mine", f'base = "{RIGS_DIR / "dry"}"\nname = "mine"\n')
    assert P.load_package(folder).name == "mine"
    _write(folder, f'base = "{RIGS_DIR / "dry"}"\nname = "mine2"\n')
    assert P.load_package(folder).name == "mine2"
