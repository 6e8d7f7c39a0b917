"""Issue 15 item 7: the on-disk compile cache, keyed by the sources' content and the compiler's
version; a hit loads without blark."""
import json
import subprocess
import sys

from rthmt_mj.plc import cache, compiler
from rthmt_mj.plc.runtime import PLC

SRC = "PROGRAM T\nVAR\n n : INT;\nEND_VAR\nn := n + {step};\nEND_PROGRAM\n"

PROBE = """
import json, sys, time
from rthmt_mj.plc.runtime import PLC
t = time.perf_counter()
plc = PLC.from_files([sys.argv[1]], ["T"])
plc.scan()
print(json.dumps({"n": plc.read("T.n"), "blark": "blark" in sys.modules,
                  "s": time.perf_counter() - t}))
"""


def _probe(path, cache_dir):
    proc = subprocess.run([sys.executable, "-c", PROBE, str(path)], capture_output=True,
                          text=True, timeout=120, env={**__import__("os").environ,
                                                       "RTHMT_PLC_CACHE": str(cache_dir)})
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_a_second_process_loads_the_compiled_program_without_blark(tmp_path):
    path = tmp_path / "t.st"
    path.write_text(SRC.format(step=2))
    first = _probe(path, tmp_path / "cache")
    assert first == {**first, "n": 2, "blark": True}
    assert len(list((tmp_path / "cache").glob("*.pkl"))) == 1
    second = _probe(path, tmp_path / "cache")
    assert second == {**second, "n": 2, "blark": False}
    path.write_text(SRC.format(step=3))  # new content: a new entry, compiled again
    third = _probe(path, tmp_path / "cache")
    assert third == {**third, "n": 3, "blark": True}
    assert len(list((tmp_path / "cache").glob("*.pkl"))) == 2


def test_the_key_follows_content_and_compiler_version(tmp_path, monkeypatch):
    path = tmp_path / "t.st"
    path.write_text(SRC.format(step=2))
    key = cache.source_key([path])
    assert cache.source_key([path]) == key
    path.write_text(SRC.format(step=2) + "\n")
    assert cache.source_key([path]) != key
    k2 = cache.source_key([path])
    monkeypatch.setattr(cache, "compiler_version", lambda: "another compiler")
    assert cache.source_key([path]) != k2


def test_a_damaged_entry_is_rebuilt_and_off_writes_nothing(tmp_path, monkeypatch):
    path = tmp_path / "t.st"
    path.write_text(SRC.format(step=5))
    monkeypatch.setenv("RTHMT_PLC_CACHE", str(tmp_path / "c"))
    compiler._CACHE.clear()
    PLC.from_files([path], ["T"])
    (entry,) = (tmp_path / "c").glob("*.pkl")
    entry.write_bytes(b"not a pickle")
    compiler._CACHE.clear()
    plc = PLC.from_files([path], ["T"])
    plc.scan()
    assert plc.read("T.n") == 5 and entry.read_bytes() != b"not a pickle"
    monkeypatch.setenv("RTHMT_PLC_CACHE", "off")
    compiler._CACHE.clear()
    path.write_text(SRC.format(step=6))
    PLC.from_files([path], ["T"])
    assert len(list((tmp_path / "c").glob("*.pkl"))) == 1


def test_a_copy_of_the_sources_elsewhere_is_a_hit_naming_the_copy(tmp_path, monkeypatch):
    """`rthmt rig new` / rig check copy a package's PLC: the same content in another folder
    loads from the cache, and its origins and symbol tables name the copy, not the first."""
    bad = SRC.format(step=2).replace("n := n + 2;", "n := n + 2;\nn := n / 0;")
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "t.st").write_text(bad)
    monkeypatch.setenv("RTHMT_PLC_CACHE", str(tmp_path / "c"))
    compiler._CACHE.clear()
    first = PLC.from_files([tmp_path / "a" / "t.st"], ["T"])
    assert first.project.compiler.pous["t"].file == str(tmp_path / "a" / "t.st")

    def no_compile(paths):
        raise AssertionError("compiled again")

    monkeypatch.setattr(compiler, "_compile", no_compile)
    copy = PLC.from_files([tmp_path / "b" / "t.st"], ["T"])
    assert len(list((tmp_path / "c").glob("*.pkl"))) == 1
    files = {f for f, _ in copy.project.origin if f}
    assert files == {str(tmp_path / "b" / "t.st")}
    assert copy.project.compiler.pous["t"].file == str(tmp_path / "b" / "t.st")
    copy.scan()  # the division by zero stops the PLC, naming the copy's file and line
    assert copy.stopped and str(copy.fault).startswith(f"{tmp_path / 'b' / 't.st'}:6:")
