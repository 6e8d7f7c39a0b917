"""Running a study and reading its result file, results/NAME/result.json:
``{"stamp": ..., "run_time_s": ..., "values": {...}, "render": {KEY: markdown}}``."""
from __future__ import annotations

import hashlib
import json
import math
import shutil
import time
from pathlib import Path

from ..errors import RthmtError
from .registry import Study, find
from .stamp import stamp

RESULTS_DIR = "results"


def result_path(name: str, root: Path) -> Path:
    return root / RESULTS_DIR / name / "result.json"


def load_result(name: str, root: Path) -> dict | None:
    path = result_path(name, root)
    if not path.exists():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise RthmtError(f"{path}: line {exc.lineno}: not JSON ({exc.msg})") from None


def _plain(value):
    """JSON without NaN: a non-finite float is written as null."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        return _plain(value.item())  # a numpy scalar
    return value


def content_hash(result: dict) -> str:
    body = json.dumps({"values": result.get("values"), "render": result.get("render")},
                      sort_keys=True)
    return hashlib.sha256(body.encode()).hexdigest()


def run_study(study: Study, root: Path, out_root: Path | None = None) -> dict:
    """Run ``study`` and write its result under ``out_root`` (default: the checkout's
    results/): the study's function gets its own folder for figures and writes nothing
    else (the folder is emptied first)."""
    out_dir = (out_root or root / RESULTS_DIR) / study.name
    if out_dir.exists():
        shutil.rmtree(out_dir)  # a figure the study no longer makes does not stay behind
    out_dir.mkdir(parents=True)
    made = stamp(study, root)
    for name in study.uses:
        other = load_result(name, root)  # always the checkout's: what the docs show
        if other is None:
            raise RthmtError(f"study {study.name} reads the result of {name}: run that first "
                             f"(rthmt study run {name})")
        made["uses"][name] = other["stamp"].get("result_hash")
    start = time.perf_counter()
    body = study.function()(out_dir)
    run_time_s = time.perf_counter() - start
    if not isinstance(body, dict) or "render" not in body:
        raise RthmtError(f"study {study.name}: its function returned no 'render' table")
    result = _plain({"stamp": made, "run_time_s": round(run_time_s, 1),
                     "values": body.get("values", {}), "render": body["render"]})
    result["stamp"]["result_hash"] = content_hash(result)
    path = out_dir / "result.json"
    path.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    return result


def run_by_name(name: str, root: Path, out_root: Path | None = None) -> dict:
    return run_study(find(name), root, out_root)
