from pathlib import Path

from rthmt_mj.plc.runtime import PLC

ST_DIR = Path(__file__).resolve().parents[1] / "rthmt_mj" / "rigs" / "dry" / "plc"


def plc_from(tmp_path: Path, body: str, decls: str = "", extra: str = "", name="t.st") -> PLC:
    """A PROGRAM T with ``decls`` in its VAR block and ``body`` as its code."""
    src = f"{extra}\nPROGRAM T\nVAR\n{decls}\nEND_VAR\n{body}\nEND_PROGRAM\n"
    path = tmp_path / name
    path.write_text(src)
    return PLC.from_files([path], ["T"])


def run(plc: PLC, cycles: int = 1) -> PLC:
    for _ in range(cycles):
        plc.scan()
    return plc
