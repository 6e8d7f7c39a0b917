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
from ..inputs import count, number
from ..scenario import check_name, load_scenario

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
    """A value as --set text (TOML): floats by repr, so an infinity stays one."""
    if isinstance(value, float):
        return repr(value)
    return json.dumps(value)


# A campaign expands to grid cells x seeds x random draws runs; each run is a simulation of
# seconds to minutes, so 10 000 runs is days of computing: beyond it is a typo, not a plan.
MAX_RUNS = 10_000
MAX_SEED = 2 ** 63 - 1  # numpy's seeds are non-negative


def _seed_list(value, src: str) -> list[int]:
    if isinstance(value, int) and not isinstance(value, bool):
        count(value, src, "seeds", low=1, high=MAX_RUNS)
        return list(range(value))
    if not isinstance(value, list) or not value:
        raise ConfigError("must be an integer count (>= 1) or a non-empty list of integers",
                          src, "seeds")
    for i, seed in enumerate(value):
        count(seed, src, f"seeds[{i}]", low=0, high=MAX_SEED)
    return list(value)


def _random_spec(key: str, spec, src: str) -> None:
    where = f"random.{key}"
    if not (isinstance(spec, dict) and len(spec) == 1
            and next(iter(spec)) in ("uniform", "normal", "choice")):
        raise ConfigError("must be {uniform = [lo, hi]}, {normal = [mean, sd]} or "
                          "{choice = [...]}", src, where)
    (kind, args), = spec.items()
    if not isinstance(args, list):
        raise ConfigError(f"{kind} needs a list, got {args!r}", src, where)
    if kind == "choice":
        if not args:
            raise ConfigError("choice needs at least one value", src, where)
        return
    if len(args) != 2:
        raise ConfigError(f"{kind} needs two numbers, got {args!r}", src, where)
    a = number(args[0], src, f"{where}.{kind}[0]")
    b = number(args[1], src, f"{where}.{kind}[1]")
    if kind == "uniform" and a > b:
        raise ConfigError(f"uniform needs lo <= hi, got {args!r}", src, where)
    if kind == "normal" and b < 0:
        raise ConfigError(f"normal needs a standard deviation >= 0, got {b!r}", src, where)


def load_campaign(path: str | Path) -> Campaign:
    """Read and check a campaign file (docs/reference/campaign-files.md); every error names the file and
    key, and nothing runs before the whole file is checked."""
    path = Path(path)
    table = load_toml(path, "campaign file")
    src = str(path)
    check_keys(table, KEYS, src)
    name = table.get("name", path.stem)
    if not isinstance(name, str):
        raise ConfigError("expected a string", src, "name")
    check_name(name, src)
    if not isinstance(table.get("description", ""), str):
        raise ConfigError("expected a string", src, "description")
    if "scenario" not in table:
        raise ConfigError("missing", src, "scenario")
    if not isinstance(table["scenario"], str) or not table["scenario"]:
        raise ConfigError("expected the scenario file's path (a string)", src, "scenario")
    scenario = (path.parent / table["scenario"]).resolve()
    if not scenario.is_file():
        raise ConfigError(f"{scenario} is {'a directory' if scenario.is_dir() else 'not found'}"
                          ", not a scenario file", src, "scenario")
    base_overrides = table.get("overrides", [])
    if not isinstance(base_overrides, list) or not all(isinstance(o, str) for o in base_overrides):
        raise ConfigError("must be a list of KEY=VALUE strings", src, "overrides")
    base_overrides = list(base_overrides)
    seeds = _seed_list(table.get("seeds", [0]), src)
    metrics = table.get("metrics", ["outcome"])
    if not isinstance(metrics, list) or not metrics or not all(
            isinstance(m, str) and m for m in metrics):
        raise ConfigError("must be a non-empty list of metric names (strings)", src, "metrics")
    grid = table.get("grid", {})
    if not isinstance(grid, dict):
        raise ConfigError("must be a table ([grid] with KEY = [values])", src, "grid")
    for key, values in grid.items():
        if not isinstance(values, list) or not values:
            raise ConfigError("must be a non-empty list", src, f"grid.{key}")
        for i, v in enumerate(values):
            if isinstance(v, float):
                number(v, src, f"grid.{key}[{i}]")
    random = table.get("random", {})
    if not isinstance(random, dict):
        raise ConfigError("must be a table ([random] with count, seed and KEY = {...})", src,
                          "random")
    random = dict(random)
    if random and "count" not in random:
        raise ConfigError("missing: the number of draws per grid cell and seed (count = N)",
                          src, "random.count")
    n_draws = count(random.pop("count", 0), src, "random.count", low=1 if random else 0,
                    high=MAX_RUNS)
    rseed = count(random.pop("seed", 0), src, "random.seed", low=0, high=MAX_SEED)
    if n_draws and not random:
        raise ConfigError("count without any KEY = {uniform/normal/choice} to draw", src,
                          "random.count")
    for key, spec in random.items():
        _random_spec(key, spec, src)
    cells = 1
    for values in grid.values():
        cells *= len(values)
    total = cells * len(seeds) * max(n_draws, 1)
    if total > MAX_RUNS:
        raise ConfigError(f"{total} runs ({cells} grid cells x {len(seeds)} seeds x "
                          f"{max(n_draws, 1)} draws); at most {MAX_RUNS}", src, "grid")
    rng = np.random.default_rng(rseed)
    combos = [dict(zip(grid, values)) for values in itertools.product(*grid.values())] or [{}]
    runs = []
    for combo in combos:
        for seed in seeds:
            draws_list = [{}]
            if n_draws:
                draws_list = []
                for _ in range(n_draws):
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
    # every run's scenario must load (once per distinct set of values; seeds do not change
    # what is checked): a bad key or value is found, naming the run, before anything runs
    checked = set()
    for run in runs:
        if tuple(run.overrides) in checked:
            continue
        checked.add(tuple(run.overrides))
        try:
            load_scenario(scenario, run.overrides, run.seed)
        except ConfigError as exc:
            what = ", ".join(f"{k}={_fmt(v)}" for k, v in run.params.items()) or "overrides"
            raise ConfigError(f"{run.run_id} ({what}, seed {run.seed}): {exc}", src,
                              "scenario") from None
    return Campaign(name, path, scenario, metrics, runs, list(grid) + list(random))
