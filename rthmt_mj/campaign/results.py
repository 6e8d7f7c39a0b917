"""The table `rthmt sweep` prints when it ends: one line per run, its parameters, outcome and
metrics."""
from __future__ import annotations


def _fmt(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def results_table(rows: list[dict], metrics: list[str], max_width: int = 24) -> str:
    params = sorted({k for r in rows for k in r if k.startswith("param:")})
    head = ["run", "seed", *(p[len("param:"):] for p in params), "outcome",
            *(m for m in metrics if m != "outcome")]
    body = []
    for r in rows:
        outcome = "failed" if r.get("status") == "failed" else r.get("outcome") or "-"
        body.append([r["run_id"], _fmt(r.get("seed")), *(_fmt(r.get(p)) for p in params),
                     outcome, *(_fmt(r.get(f"metric:{m}")) for m in metrics if m != "outcome")])
    cells = [head] + body
    cells = [[c if len(c) <= max_width else c[:max_width - 1] + "~" for c in line]
             for line in cells]
    widths = [max(len(line[i]) for line in cells) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(line, widths)).rstrip() for line in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"
