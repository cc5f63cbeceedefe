"""The study's table and report: one line per point (its settings, status, the tabulated
quantities and their errors against the measurements, wall time, particle-steps/s), written
as CSV (and Parquet, for pandas), Markdown and HTML; and figures overlaying, for each varied
key, the records of the points that vary only that key with the measured record (the
thesis' figures 5-9…5-12).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

from sphflume import experiments
from sphflume.io import report
from sphflume.io.results import Run

#: The columns every line has after the settings.
RUN_COLUMNS = ("status", "t_end", "steps", "particles", "threads", "wall_s", "point_s", "particle_steps_per_s",
               "attempt", "host", "diagnosis")


@dataclass
class Table:
    """A sweep's results: ``keys`` (the varied keys), ``lines`` (one dict per point: its
    ``settings``, ``name`` and the worker's summary) and the sweep's ``wall_s`` [s]."""
    keys: list
    lines: list
    wall_s: float = 0.0
    folder: Path | None = None
    meta: dict = field(default_factory=dict)

    def quantities(self) -> list[tuple[str, str]]:
        """(quantity, unit) of every tabulated row, in the order the points first give them."""
        seen = {}
        for line in self.lines:
            for r in line.get("rows", []):
                seen.setdefault(r["quantity"], r["unit"])
        return list(seen.items())

    def records(self) -> list[dict]:
        """Flat rows: the settings, the run columns, then per quantity its value and error
        (relative, or in the quantity's unit where the target is absolute)."""
        out = []
        qs = self.quantities()
        for line in self.lines:
            rec = {k: line["settings"].get(k) for k in self.keys}
            rec.update({c: line.get(c) for c in RUN_COLUMNS})
            by = {r["quantity"]: r for r in line.get("rows", [])}
            for q, unit in qs:
                r = by.get(q, {})
                rec[_col(q, unit)] = r.get("value")
                rec[f"{q} error"] = r.get("error")
            out.append(rec)
        return out

    def to_pandas(self):
        """The flat rows as a pandas DataFrame (pandas must be installed)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_pandas needs pandas: pip install pandas") from None
        return pd.DataFrame(self.records())

    def write_csv(self, path: Path) -> Path:
        recs = self.records()
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(recs[0]) if recs else list(self.keys))
            w.writeheader()
            for r in recs:
                w.writerow({k: _csv_value(v) for k, v in r.items()})
        return path

    def write_parquet(self, path: Path) -> Path:
        """The flat rows as Parquet (pyarrow must be installed: ``pip install pyarrow``)."""
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise ImportError("Parquet output needs pyarrow: pip install pyarrow (the CSV beside it has the same "
                              "table)") from None
        recs = self.records()
        cols = {k: [_parquet_value(r[k]) for r in recs] for k in (recs[0] if recs else self.keys)}
        pq.write_table(pa.table(cols), path)
        return path


def _col(q: str, unit: str) -> str:
    return f"{q} [{unit}]" if unit else q


def _csv_value(v):
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return "" if v is None else v


def _parquet_value(v):
    return str(v) if isinstance(v, (list, dict, tuple)) else v


def _cell(v, digits=4) -> str:
    return report._fmt(v, digits) if not isinstance(v, int) or isinstance(v, bool) else f"{v:,}"


def write_report(table: Table, out: Path, title: str, intro: list[str]) -> tuple[Path, Path]:
    """``sweep.md`` / ``sweep.html`` in ``out``, with the figures (see the module)."""
    qs = table.quantities()
    head = list(table.keys) + ["status", "stepping [s]", "point [s]", "particle-steps/s"] + [f"Q{j + 1}" for j in range(len(qs))]
    cells = []
    for line in table.lines:
        by = {r["quantity"]: r for r in line.get("rows", [])}
        row = [_cell(line["settings"].get(k)) for k in table.keys]
        st = line.get("status") or "?"
        if st != "completed" and line.get("diagnosis"):
            st += f" ({line['diagnosis'][:60]})"
        row += [st, _cell(line.get("wall_s"), 3), _cell(line.get("point_s"), 3), _cell(line.get("particle_steps_per_s"), 3)]
        for q, _ in qs:
            r = by.get(q)
            row.append("—" if r is None else _value_and_error(r))
        cells.append(row)
    legend = [f"Q{j + 1}: {q}" + (f" [{u}]" if u else "") + _measured(table, q) for j, (q, u) in enumerate(qs)]
    figs = figures(table, out)
    return report.write_pages(out, "sweep", title, intro, head, cells, figs, legend, 1500)


def _measured(table: Table, q: str) -> str:
    for line in table.lines:
        for r in line.get("rows", []):
            if r["quantity"] == q and r.get("measured") not in (None, ""):
                return f" — measured {report._fmt(r['measured'])}" + (f", target {r['target']}" if r.get("target") else "")
    return ""


def _value_and_error(r: dict) -> str:
    v = report._fmt(r.get("value"))
    e = r.get("error")
    if e is None:
        return v
    s = f"{e:+.3g} {r['unit']}" if r.get("absolute") else f"{100 * e:+.1f} %"
    mark = {True: " ✓", False: " ✗"}.get(r.get("passed"), "")
    return f"{v} ({s}{mark})"


def one_at_a_time(table: Table, key: str) -> list[dict]:
    """The lines that vary only ``key``: every other varied key at its first value (the base
    point of a one-parameter-at-a-time study); in a zipped sweep, every line."""
    if table.meta.get("zip"):
        return list(table.lines)
    base = {k: table.lines[0]["settings"][k] for k in table.keys} if table.lines else {}
    return [ln for ln in table.lines if all(ln["settings"][k] == base[k] for k in table.keys if k != key)]


def figures(table: Table, out: Path) -> list:
    """For each varied key, the records of the points that vary only it, overlaid (with the
    measured records of a laboratory case)."""
    from sphflume.experiments.common import draw_records
    out_figs = []
    for key in table.keys:
        lines = [ln for ln in one_at_a_time(table, key) if ln.get("folder") and ln.get("status") == "completed"]
        if len(lines) < 2:
            continue
        runs = [Run(ln["folder"]) for ln in lines]
        groups = [record_groups(r) for r in runs]
        labels = [f"{key} = {ln['settings'][key]}" for ln in lines]
        for k, grp in enumerate(groups[0]):
            others = [(labels[j], g[k]["panels"]) for j, g in enumerate(groups) if k < len(g) and g[k]["name"] == grp["name"]]
            named = dict(grp, name=f"{grp['name']}__{_safe(key)}", caption=f"{grp['caption']} — varying {key}")
            out_figs.append(draw_records(out, named, runs=others))
    return out_figs


def _safe(key: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "-" for c in key)


def record_groups(run: Run) -> list[dict]:
    """A run's record groups (``experiments.common.draw_records``): a laboratory case's own,
    beside its measurements; otherwise every gauge and force component of the run."""
    exp = experiments.get(run.info["case"].get("name", ""))
    if exp is not None:
        return exp.records(run)
    out = []
    for name, ylabel in (("gauges", "surface z [m]"), ("forces", "F [N/m]"), ("pressure", "p [Pa]")):
        s = run.series(name)
        if s is None or not s.t.size:
            continue
        panels = [dict(title=col, ylabel=ylabel, xlim=None, ref=[], sim=(s.t, s[col])) for col in s.names]
        out.append(dict(name=name, xlabel="t [s]", panels=panels, caption=f"The {name} records"))
    return out
