"""What a result was made from: the commit, whether the tree was dirty, the dependency
versions, and content hashes of its code and inputs (a hash, not a file time: a checkout or a
merge touches every file's time). A result is stale where a hash differs."""
from __future__ import annotations

import hashlib
import platform
import subprocess
from importlib import metadata
from pathlib import Path

# the libraries a number can depend on (the physics, the solvers, the file formats)
DEPENDENCIES = ("numpy", "scipy", "mujoco", "numba", "pyarrow", "blark", "moordyn", "moorpy")
CODE_SUFFIXES = (".py", ".toml", ".st", ".xml", ".txt", ".json")


def _git(root: Path, *args: str) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                             timeout=30, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()


def file_hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def tree_hash(root: Path, paths) -> str:
    """One hash over the files under ``paths`` (files or folders, relative to ``root``) with
    the suffixes of code and data, in a fixed order; caches and byte code excluded."""
    h = hashlib.sha256()
    for rel in sorted(paths):
        p = root / rel
        files = [p] if p.is_file() else sorted(
            f for f in p.rglob("*") if f.is_file() and f.suffix in CODE_SUFFIXES
            and "__pycache__" not in f.parts)
        for f in files:
            h.update(str(f.relative_to(root)).encode())
            h.update(b"\0")
            h.update(f.read_bytes())
    return h.hexdigest()


def versions() -> dict:
    out = {"python": platform.python_version()}
    for name in DEPENDENCIES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def dependency_paths(study, root: Path) -> tuple[str, ...]:
    return (*study.code, study.module_file(root))


def stamp(study, root: Path) -> dict:
    """The stamp of a result made now; ``dirty``: the study's code or inputs differ from the
    commit (other files, the results and docs among them, do not count)."""
    paths = (*dependency_paths(study, root), *study.inputs)
    status = _git(root, "status", "--porcelain", "--", *paths)
    return {"study": study.name,
            "commit": _git(root, "rev-parse", "HEAD"),
            "dirty": bool(status),
            "versions": versions(),
            "code_hash": tree_hash(root, dependency_paths(study, root)),
            "inputs": {rel: file_hash(root / rel) for rel in study.inputs},
            "uses": {}}


def stale_reasons(study, result: dict | None, root: Path, results_of=None) -> list[str]:
    """Why ``result`` no longer stands for the code and inputs (empty: it does)."""
    if result is None:
        return ["no result (never run)"]
    made = result.get("stamp", {})
    out = []
    if made.get("code_hash") != tree_hash(root, dependency_paths(study, root)):
        out.append("its code changed (" + ", ".join(dependency_paths(study, root)) + ")")
    for rel in study.inputs:
        if not (root / rel).exists():
            out.append(f"input {rel} is gone")
        elif made.get("inputs", {}).get(rel) != file_hash(root / rel):
            out.append(f"input {rel} changed")
    for name, made_hash in made.get("uses", {}).items():
        other = results_of(name) if results_of else None
        if other is None or other.get("stamp", {}).get("result_hash") != made_hash:
            out.append(f"the result of {name} it reads changed")
    if made.get("dirty"):
        out.append("made from a dirty tree (commit the code, then run it again)")
    return out
