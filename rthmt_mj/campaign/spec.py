"""Campaign files: a base scenario, a grid and/or random draws over any --set key, seeds, the
metrics to collect.

    name = "stability_map"
    scenario = "../instability.toml"     # relative to this file
    overrides = ["duration_s=8"]         # --set for every run
    seeds = [0]                          # or: seeds = 20 (0..19)
    metrics = ["outcome", "trip_time_s", "J2_pct"]
    [grid]                               # every combination
    "rig.carriage_mass_kg" = [1.0, 2.0, 5.0, 15.0]
    [random]                             # `count` draws per seed, from the campaign's seed
    count = 4
    seed = 0
    "rig.friction_kinetic_n" = {uniform = [2.0, 4.0]}
"""
from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import check_keys, load_toml
from ..errors import ConfigError
from ..scenario import load_scenario

KEYS = {"name", "scenario", "overrides", "seeds", "metrics", "grid", "random", "description"}


@dataclass
class RunSpec:
    run_id: str
    params: dict  # key -> value, the swept and drawn ones
    seed: int
    overrides: list[str] = field(default_factory=list)


@dataclass
class Campaign:
    name: str
    path: Path
    scenario: Path
    metrics: list[str]
    runs: list[RunSpec]
    swept: list[str]


def _fmt(value) -> str:
    return json.dumps(value)


def load_campaign(path: str | Path) -> Campaign:
    path = Path(path)
    table = load_toml(path, "campaign file")
    src = str(path)
    check_keys(table, KEYS, src)
    if "scenario" not in table:
        raise ConfigError("missing", src, "scenario")
    scenario = (path.parent / table["scenario"]).resolve()
    base_overrides = list(table.get("overrides", []))
    if not all(isinstance(o, str) for o in base_overrides):
        raise ConfigError("must be a list of KEY=VALUE strings", src, "overrides")
    seeds = table.get("seeds", [0])
    if isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            raise ConfigError("must be >= 1", src, "seeds")
        seeds = list(range(seeds))
    if not isinstance(seeds, list) or not all(isinstance(s, int) for s in seeds):
        raise ConfigError("must be an integer count or a list of integers", src, "seeds")
    metrics = table.get("metrics", ["outcome"])
    grid = table.get("grid", {})
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise ConfigError("must be a non-empty list", src, f"grid.{key}")
    random = dict(table.get("random", {}))
    count = int(random.pop("count", 0))
    rseed = int(random.pop("seed", 0))
    for key, spec in random.items():
        if not (isinstance(spec, dict) and len(spec) == 1
                and next(iter(spec)) in ("uniform", "normal", "choice")):
            raise ConfigError("must be {uniform = [lo, hi]}, {normal = [mean, sd]} or "
                              "{choice = [...]}", src, f"random.{key}")
    rng = np.random.default_rng(rseed)
    combos = [dict(zip(grid, values)) for values in itertools.product(*grid.values())] or [{}]
    runs = []
    for combo in combos:
        for seed in seeds:
            draws_list = [{}]
            if count:
                draws_list = []
                for _ in range(count):
                    draw = {}
                    for key, spec in random.items():
                        (kind, args), = spec.items()
                        if kind == "uniform":
                            draw[key] = float(rng.uniform(*args))
                        elif kind == "normal":
                            draw[key] = float(rng.normal(*args))
                        else:
                            draw[key] = args[int(rng.integers(len(args)))]
                    draws_list.append(draw)
            for draw in draws_list:
                params = {**combo, **draw}
                overrides = base_overrides + [f"{k}={_fmt(v)}" for k, v in params.items()]
                digest = hashlib.sha1(json.dumps([params, seed], sort_keys=True).encode()).hexdigest()[:10]
                runs.append(RunSpec(f"run-{len(runs):04d}-{digest}", params, seed, overrides))
    # every run's scenario must load: bad keys are found before anything runs
    for run in runs[:1] + runs[-1:]:
        load_scenario(scenario, run.overrides, run.seed)
    return Campaign(table.get("name", path.stem), path, scenario, metrics, runs,
                    list(grid) + list(random))
