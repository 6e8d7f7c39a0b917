"""``rthmt rig new NAME --from RIG``: a rig package of one's own, copied from a shipped one
(or any package folder) with its own copies of the MJCF (and the files it includes), the PLC
sources and the I/O map, so that it can be changed without touching the shipped rig:

    NAME/rig.toml        the package, its paths pointing at the copies below
    NAME/model/          the MJCF and what it includes (<include file=...>, mesh files)
    NAME/plc/            the PLC sources (a folder of .st, or the TwinCAT project's folder)
    NAME/plc/<io map>    the I/O map (if it was not in the sources' folder already)
"""
from __future__ import annotations

import re
import shutil
from pathlib import Path

from ..inputs import InputError, read_toml
from .package import BASE_KEYS, find_package, load_package

FILE_ATTR = re.compile(r'\bfile\s*=\s*"([^"]+)"')


def _mjcf_files(xml: Path, root: Path, seen: set) -> None:
    """``xml`` and every file it names (include, mesh, texture...), relative to ``root``."""
    if xml in seen or not xml.is_file():
        return
    seen.add(xml)
    if xml.suffix.lower() != ".xml":
        return
    for name in FILE_ATTR.findall(xml.read_text(encoding="utf-8")):
        _mjcf_files((xml.parent / name).resolve(), root, seen)


def _repoint(copy: Path, src_dir: Path, dest_dir: Path, outside: dict, model_dir: Path) -> None:
    """The ``file=`` references of the MJCF ``copy`` (copied from ``src_dir``) that name a
    file moved into model/common (``outside``) made to name it there."""
    import os

    def new(m):
        target = (src_dir / m.group(1)).resolve()
        if target not in outside:
            return m.group(0)
        rel = os.path.relpath(model_dir / outside[target], dest_dir)
        return m.group(0).replace(m.group(1), Path(rel).as_posix())

    copy.write_text(FILE_ATTR.sub(new, copy.read_text(encoding="utf-8")), encoding="utf-8")


def _set(text: str, key: str, value: str, src: str) -> str:
    """``key = "..."`` (or ``key = [...]``, a list of paths) in rig.toml set to ``value``
    (the first such line, at its indent)."""
    pattern = re.compile(rf'^(\s*{key}\s*=\s*)("[^"]*"|\[[^\]]*\])', re.MULTILINE)
    if not pattern.search(text):
        raise InputError(f"no line {key} = \"...\" to point at the copy", src, key)
    return pattern.sub(lambda m: f'{m.group(1)}"{value}"', text, count=1)


def new_package(name: str, source: str, cwd: Path | None = None) -> Path:
    """Copy the package ``source`` (a shipped name or a folder) to the folder ``name``."""
    cwd = Path.cwd() if cwd is None else cwd
    folder = Path(name) if Path(name).is_absolute() else cwd / name
    if folder.exists():
        raise InputError("already exists: choose a new folder for the package", str(folder))
    found = find_package(source, cwd, "--from", key="--from")
    pkg = load_package(found)
    own = read_toml(found / "rig.toml", what="rig package file")
    if "base" in own:
        if set(own) <= set(BASE_KEYS) and "actuation" in own:
            return _new_based(folder, found, pkg, source)
        return _new_merged(folder, found, own, pkg, source)

    def build(tmp: Path) -> None:
        _copy_model(pkg, tmp)
        sources = pkg.plc_sources
        if sources.is_dir():
            shutil.copytree(sources, tmp / "plc", ignore=shutil.ignore_patterns("__pycache__"))
            plc_rel = "plc"
        else:  # a .plcproj: its whole folder
            shutil.copytree(sources.parent, tmp / "plc", ignore=shutil.ignore_patterns("__pycache__"))
            plc_rel = f"plc/{sources.name}"
        for extra in pkg.extra_sources:  # an actuation package's own programs (issue 18)
            if extra.is_dir():
                shutil.copytree(extra, tmp / "plc", dirs_exist_ok=True,
                                ignore=shutil.ignore_patterns("__pycache__"))
            else:
                shutil.copy2(extra, tmp / "plc" / extra.name)
        io_base = sources if sources.is_dir() else sources.parent
        if io_base in pkg.io_map.parents:
            io_rel = f"plc/{pkg.io_map.relative_to(io_base).as_posix()}"
        else:
            shutil.copy2(pkg.io_map, tmp / "plc" / pkg.io_map.name)
            io_rel = f"plc/{pkg.io_map.name}"
        text = (pkg.folder / "rig.toml").read_text(encoding="utf-8")
        src = pkg.source
        text = _set(text, "name", folder.name, src)
        text = _set(text, "model", f"model/{pkg.model.name}", src)
        text = _set(text, "sources", plc_rel, src)
        text = _set(text, "io_map", io_rel, src)
        header = (f"# Made by `rthmt rig new {folder.name} --from {source}` from {pkg.folder}: "
                  "change it freely,\n# then `rthmt rig check` it (docs/your-own-rig.md).\n")
        (tmp / "rig.toml").write_text(header + text, encoding="utf-8")

    return _staged(folder, build)  # the copy must load as its source did


def _copy_model(pkg, tmp: Path) -> None:
    """The package's MJCF and every file it names, into ``tmp``/model/. A file it names from
    outside its folder (the shipped rigs' shared rigs/common/rig_defaults.xml) is copied into
    model/common/ and the copy's reference to it rewritten, so that the new package is a
    folder of its own."""
    files: set = set()
    _mjcf_files(pkg.model, pkg.model.parent, files)
    model_root = pkg.model.parent
    outside = {f: Path("common") / f.name for f in files if model_root not in f.parents}
    if len(set(outside.values())) < len(outside):
        raise InputError("the model includes two files of one name from outside its folder: "
                         "copy the package by hand", pkg.source, "model")
    (tmp / "model").mkdir(parents=True)
    for f in sorted(files):
        rel = outside.get(f) or f.relative_to(model_root)
        dest = tmp / "model" / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(f, dest)
        if outside and f.suffix.lower() == ".xml":
            _repoint(dest, f.parent, dest.parent, outside, tmp / "model")


def _staged(folder: Path, build) -> Path:
    """``build(tmp)`` writes the new package into NAME.partial, which becomes NAME once it
    loads as a package; on any failure nothing is left."""
    tmp = folder.with_name(folder.name + ".partial")
    if tmp.exists():
        shutil.rmtree(tmp)
    try:
        tmp.mkdir(parents=True)
        build(tmp)
        load_package(tmp)
        tmp.rename(folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return folder


def _new_merged(folder: Path, found: Path, own: dict, pkg, source: str) -> Path:
    """A package written as its differences from a base (rigs/hull): its own copy of the base
    in NAME/base (made as above), its own files copied (its MJCF, if it names one) and its
    rig.toml's text kept with ``base`` and those paths pointing at the copies."""
    base_dir = (found / own["base"]).resolve()
    sources = _merged_sources(own, found, base_dir, pkg.source)

    def build(tmp: Path) -> None:
        new_package(str(tmp / "base"), str(base_dir))
        text = (found / "rig.toml").read_text(encoding="utf-8")
        src = pkg.source
        if "model" in own:
            _copy_model(pkg, tmp)
            text = _set(text, "model", f"model/{pkg.model.name}", src)
        if sources is not None:  # its own ST copied, the base's pointing at base/
            for path, rel in sources:
                if not rel.startswith("base/"):
                    dest = tmp / rel
                    dest.parent.mkdir(parents=True, exist_ok=True)
                    if path.is_dir():
                        shutil.copytree(path, dest, ignore=shutil.ignore_patterns("__pycache__"))
                    else:
                        shutil.copy2(path, dest)
            listed = ", ".join(f'"{rel}"' for _, rel in sources)
            pattern = re.compile(r'^(\s*sources\s*=\s*)(\[[^\]]*\]|"[^"]*")', re.MULTILINE)
            text = pattern.sub(lambda m: f"{m.group(1)}[{listed}]", text, count=1)
        text = _set(_set(text, "base", "base", src), "name", folder.name, src)
        header = (f"# Made by `rthmt rig new {folder.name} --from {source}` from {pkg.folder}: "
                  "its base copied to base/;\n# change it freely, then `rthmt rig check` it "
                  "(docs/your-own-rig.md).\n")
        (tmp / "rig.toml").write_text(header + text, encoding="utf-8")

    return _staged(folder, build)


def _merged_sources(own: dict, found: Path, base_dir: Path, src: str):
    """A merged package's own [plc] sources (rigs/hull: the base's ST and its own) as (path,
    path in the copy): the base's under base/, its own folder's as they are; None without
    [plc]. Anything else in [plc], or a source outside both folders: copy it by hand."""
    plc = own.get("plc")
    if plc is None:
        return None
    if not isinstance(plc, dict) or set(plc) - {"sources", "tasks"} or "sources" not in plc:
        raise InputError("a package with its own [plc] over a base other than sources and "
                         "tasks: copy it by hand", src, "plc")
    listed = plc["sources"] if isinstance(plc["sources"], list) else [plc["sources"]]
    out = []
    for value in listed:
        path = (found / str(value)).resolve()
        if path == base_dir or base_dir in path.parents:
            out.append((path, "base/" + path.relative_to(base_dir).as_posix()))
        elif found.resolve() in path.parents:
            out.append((path, path.relative_to(found.resolve()).as_posix()))
        else:
            raise InputError(f"{value}: outside the package and its base: copy it by hand",
                             src, "plc.sources")
    return out


def _new_based(folder: Path, found: Path, pkg, source: str) -> Path:
    """A package made of a base and a concept (rigs/force, rigs/cable): its own copy of the
    base in NAME/base (made as above), and NAME/rig.toml putting the same concept on it (the
    concept's ST and data stay rthmt_mj/rigs/concepts's: rthmt_mj/rig/concept_package.py)."""
    t = read_toml(found / "rig.toml", what="rig package file")

    def build(tmp: Path) -> None:
        new_package(str(tmp / "base"), str((found / t["base"]).resolve()))
        (tmp / "rig.toml").write_text(
            f"# Made by `rthmt rig new {folder.name} --from {source}` from {pkg.folder}: its base\n"
            "# copied to base/ (change it freely), the concept put on as in the source;\n"
            "# then `rthmt rig check` it (docs/your-own-rig.md).\n"
            f'name = "{folder.name}"\ndescription = "{pkg.description}"\nbase = "base"\n'
            f'actuation = "{pkg.actuation}"\n', encoding="utf-8")

    return _staged(folder, build)
