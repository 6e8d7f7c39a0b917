"""Loading a scenario: the file read, ``--set`` applied, its rig package and deck resolved
(a shipped one by name where the scenario's folder has none), every check made before
any run folder exists."""
from __future__ import annotations

import copy
import dataclasses
import re
from pathlib import Path

from ..config import ConfigError, apply_overrides, build, load_toml
from ..rig.excitation import resolve_files
from ..shipped import SCENARIOS_DIR
from .checks import MAX_NAME, _check, _range
from .schema import Scenario


def load_scenario(path: str | Path, overrides: list[str] = (), seed: int | None = None) -> Scenario:
    """Read, override and validate a scenario; errors name the file and the key."""
    path = Path(path)
    table = load_toml(path)
    if not table:  # nothing but comments: it would run the default decay without a word
        raise ConfigError("the scenario file is empty: it must say at least its kind (kind = "
                          "\"rthmt\", ...; rthmt examples lists the shipped ones)", str(path),
                          "kind")
    source = str(path) + (" (with --set)" if overrides else "")
    _resolve_deck(table, path.resolve().parent)
    _resolve_package(table, path.resolve().parent, str(path))
    resolve_files(table, path.resolve().parent)  # [[rthmt.inputs]] files
    table = apply_overrides(table, list(overrides), source)
    if any(str(o).split("=", 1)[0].strip() == "fem.deck" for o in overrides):
        _resolve_deck(table, Path.cwd())
    if any(str(o).split("=", 1)[0].strip() == "rig.package" for o in overrides):
        _resolve_package(table, Path.cwd(), source)
    _package_defaults(table)
    if seed is not None:
        table["seed"] = seed
    # the file's name, made a plain folder name; a name given in the file is checked as is
    table.setdefault("name", re.sub(r"[^A-Za-z0-9_.+-]+|\.\.+", "_", path.stem).lstrip("._+-")[:MAX_NAME]
                     or "scenario")
    scenario = build(Scenario, table, source=source)
    scenario = with_package(scenario, source)
    _check(scenario, source)
    return _wave_force(scenario, table, source)


def _wave_force(s: Scenario, table: dict, source: str) -> Scenario:
    """The environmental sine given as a force (rig or full scale) becomes the drive's
    amplitude in counts: F / (k_spring x the set point's bit)."""
    r = s.rthmt
    given = [k for k in ("wave_amplitude_counts", "wave_force_amplitude_n",
                         "wave_force_amplitude_full_n")
             if isinstance(table.get("rthmt"), dict) and k in table["rthmt"]]
    if len(given) > 1:
        raise ConfigError(f"give one of rthmt.{', rthmt.'.join(given)}", source,
                          f"rthmt.{given[-1]}")
    force = r.wave_force_amplitude_n
    if r.wave_force_amplitude_full_n is not None:
        from ..scaling import for_scenario

        force = for_scenario(s).force_to_model(r.wave_force_amplitude_full_n)
    if force is None:
        return s
    key = "rthmt.wave_force_amplitude_" + ("n" if r.wave_force_amplitude_n is not None
                                            else "full_n")
    _range(force, source, key, low=0, low_open=True)
    # the package's environmental drive: its spring's stiffness and its software limit
    from ..rig.package import package_of
    from ..rig.springs import drive_limit, environmental_drive, springs_of

    pkg = package_of(s.rig)
    found = environmental_drive(pkg, pkg.coupled[0].axis)
    if found is None:
        raise ConfigError(f"the rig package {pkg.source} has no environmental drive to make "
                          "the wave force", source, key)
    k = springs_of(pkg, s.rig)[found[0]].stiffness_n_per_m
    try:
        limit, limit_key = drive_limit(s, found[1])
    except (AttributeError, TypeError, ValueError):
        raise ConfigError(f"the environmental drive's software_limit {found[1].limit_key!r} is "
                          "not a scenario key", str(pkg.source), "drives.software_limit") from None
    if force > k * limit:
        raise ConfigError(f"{force:.4g} N on the rig needs the environmental drive beyond its "
                          f"software limit ({k:g} N/m x {limit:g} m = {k * limit:.4g} N, "
                          f"{limit_key})", source, key)
    counts = force / (k * s.drive.position_bit_m)
    return dataclasses.replace(s, rthmt=dataclasses.replace(r, wave_amplitude_counts=counts))


def _resolve_package(table: dict, folder: Path, source: str) -> None:
    """A rig.package made absolute: against ``folder``, or a shipped package's name."""
    from ..rig.package import find_package

    rig = table.get("rig")
    if isinstance(rig, dict) and isinstance(rig.get("package"), str) and rig["package"]:
        rig["package"] = str(find_package(rig["package"], folder, source))


def _merge_under(table: dict, defaults: dict) -> None:
    for key, value in defaults.items():
        if isinstance(value, dict) and isinstance(table.get(key), dict):
            _merge_under(table[key], value)
        elif key not in table:
            table[key] = value


def _package_defaults(table: dict) -> None:
    """The rig package's [defaults] under the scenario's own values (checked as a scenario
    of their own first, so that an error names rig.toml and the key)."""
    from ..rig.package import load_package

    rig = table.get("rig")
    if not (isinstance(rig, dict) and isinstance(rig.get("package"), str) and rig["package"]):
        return
    package = load_package(rig["package"])
    if package.defaults:
        build(Scenario, copy.deepcopy(package.defaults), source=f"{package.source} [defaults]")
        _merge_under(table, copy.deepcopy(package.defaults))


def with_package(s: Scenario, source: str | None = None) -> Scenario:
    """The scenario with its rig package named (an absolute rig.package) and rig.model its
    MJCF file's name: the package given, or the shipped one of the old rig.model value."""
    from ..rig.package import legacy_models, load_package, shipped, shipped_names

    r = s.rig
    if r.package:
        package = load_package(r.package)
        if r.model and r.model != package.model.name:
            raise ConfigError(f"the rig package {package.folder} has its own model "
                              f"({package.model.name}); leave rig.model out", source, "rig.model")
    else:
        if r.model and r.model not in legacy_models():
            raise ConfigError(f"{r.model!r} is not a shipped model: name the rig as rig.package "
                              f"= \"rigs/NAME\" (shipped: {', '.join(shipped_names())})", source,
                              "rig.model")
        if s.kind == "rthmt_2dof" and r.model in ("", "rig.xml"):
            name = "2dof"  # the 2-DOF rig's package, as kind rthmt_2dof meant before packages
        else:
            name = legacy_models().get(r.model, "dry")
        package = load_package(shipped(name))
    key = "rig.package" if r.package else "rig.model"
    if r.actuation:
        from ..rig.concept_package import with_actuation

        with_actuation(package, r.actuation, source=source)
    if s.kind == "rthmt_2dof" and package.dof < 2:
        raise ConfigError(f"kind rthmt_2dof needs a rig package with 2 or more coupled DOFs; "
                          f"{package.name} couples {package.dof} (kind = \"rthmt\" runs any "
                          "package)", source, key)
    if package.dof >= 2 and s.kind == "rthmt":
        # the one loop (rthmt_mj/loop/hybrid.py) runs any N; the kind says the run's
        # criteria and report are per DOF (named for the first such rig, rigs/2dof)
        s = dataclasses.replace(s, kind="rthmt_2dof")
    elif package.dof != 1 and s.kind != "rthmt_2dof":
        raise ConfigError(f"kind {s.kind} runs on a 1-DOF rig package; {package.name} couples "
                          f"{package.dof}", source, key)
    return dataclasses.replace(s, rig=dataclasses.replace(
        r, package=str(package.folder), model=package.model.name))


def _resolve_deck(table: dict, folder: Path) -> None:
    """A relative fem.deck made absolute against ``folder`` (the scenario file's folder, or
    the working directory for --set), or the shipped deck of that name (rthmt_mj.shipped)
    where ``folder`` has none."""
    fem = table.get("fem")
    if isinstance(fem, dict) and isinstance(fem.get("deck"), str) and fem["deck"]:
        deck = Path(fem["deck"])
        if not deck.is_absolute():
            mine = folder / deck
            # a scenario copied out of the package (`rthmt examples`) without its decks/
            # still finds a shipped deck of the same relative name
            shipped = SCENARIOS_DIR / deck
            fem["deck"] = str(shipped if not mine.exists() and shipped.is_file() else mine)


