"""A sweep's plan: the case, the settings every point shares, the variations, and the points
they make (a full grid, or paired lists with ``zip``), each with the folder named by its
settings. Every point's case is validated here, before any run starts, so that a bad value
is refused with its key (and the sweep file, where there is one) while nothing has run.

A varied key is a dotted case key (``resolution.coef_h``, ``eos.coef_sound``,
``scheme.beta``) or the name of a variant group (``resolution``, ``scheme``, ``domain``),
whose values are the case's variant names (``--vary resolution=preview,medium,thesis``).
"""
from __future__ import annotations

import itertools
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from sphflume.setup.case import Case, CaseError, load_case
from sphflume.setup.case.variants import VARIANT_GROUPS, parse_value

#: ``--vary resolution=…`` picks a variant of that group (the group's singular name).
VARIANT_KEYS = {g[:-1]: g for g in VARIANT_GROUPS}  # resolution → resolutions, …

#: Characters a point's folder name keeps; any other becomes '-'.
_UNSAFE = re.compile(r"[^A-Za-z0-9._=+-]")


@dataclass(frozen=True)
class Point:
    """One run of the sweep: its ``settings`` (varied key → value, in the order varied), the
    case ``overrides`` and ``variants`` they make with the shared ones, and its folder name."""
    settings: dict
    overrides: dict
    variants: dict
    name: str

    def refused(self, err: CaseError) -> CaseError:
        """``err`` (this point's case refused) with the point's settings named in it."""
        where = ", ".join(f"{k}={v!r}" for k, v in self.settings.items())
        return CaseError(err.file, err.key, f"{err.reason} (sweep point {where})")


@dataclass
class Plan:
    """What to run: ``case`` (a built-in name or a TOML path), ``vary`` (key → list of
    values), ``zip`` (paired lists instead of a grid), ``one_at_a_time`` (the base point — every
    key at its first value — and each key varied alone from it: the thesis' §5.4 design,
    1 + Σ(n − 1) points instead of Π n), the shared ``overrides`` and
    ``variants``, ``end_time`` [s] (None: each point's case's), ``quantities`` (substrings
    picking the report rows to tabulate; empty: all) and ``source`` (the sweep file, for
    messages)."""
    case: str
    vary: dict
    zip: bool = False
    overrides: dict = field(default_factory=dict)
    variants: dict = field(default_factory=dict)
    end_time: float | None = None
    quantities: list = field(default_factory=list)
    source: str = "--vary"
    one_at_a_time: bool = False

    def check_keys(self) -> None:
        """A variant group varied and also fixed, or a key both varied and set, is ambiguous."""
        for k in self.vary:
            if k in VARIANT_KEYS and VARIANT_KEYS[k] in self.variants:
                raise CaseError(self.source, k, f"varied and also fixed to '{self.variants[VARIANT_KEYS[k]]}': "
                                "give one or the other")
            if k in self.overrides:
                raise CaseError(self.source, k, "varied and also set for every point: give one or the other")

    def points(self) -> list[Point]:
        """The points, in grid order (the last key varies fastest) or paired."""
        keys = list(self.vary)
        if not self.zip:
            for k, v in self.vary.items():
                _distinct(self.source, k, v)
        if self.zip and self.one_at_a_time:
            raise CaseError(self.source, "zip", "zip and one at a time are two designs: choose one")
        if self.one_at_a_time:
            base = tuple(v[0] for v in self.vary.values())
            combos = [base] + [base[:j] + (v,) + base[j + 1:] for j, k in enumerate(keys) for v in self.vary[k][1:]]
        elif self.zip:
            lengths = {k: len(v) for k, v in self.vary.items()}
            if len(set(lengths.values())) > 1:
                raise CaseError(self.source, keys[0], "with zip every varied key needs as many values: "
                                + ", ".join(f"{k} has {n}" for k, n in lengths.items()))
            combos = list(zip(*self.vary.values()))
        else:
            combos = list(itertools.product(*self.vary.values()))
        out, names = [], {}
        for combo in combos:
            settings = dict(zip(keys, combo))
            over, var = dict(self.overrides), dict(self.variants)
            for k, v in settings.items():
                if k in VARIANT_KEYS:
                    var[VARIANT_KEYS[k]] = v
                else:
                    over[k] = v
            name = folder_name(settings)
            if name in names:
                raise CaseError(self.source, keys[0], f"two points would share the folder '{name}' "
                                f"({names[name]} and {settings}): give values that differ in letters or digits")
            names[name] = settings
            out.append(Point(settings, over, var, name))
        return out

    def cases(self) -> list[tuple[Point, Case]]:
        """Every point with its validated case; the first bad one raises ``CaseError`` naming
        the point's settings and the key."""
        out = []
        for p in self.points():
            try:
                out.append((p, load_case(self.case, p.overrides, p.variants)))
            except CaseError as err:
                raise p.refused(err) from None
        return out


def folder_name(settings: dict) -> str:
    """A point's folder: ``key=value`` joined by ``__``, e.g.
    ``resolution.coef_h=1.2__eos.coef_sound=20`` (a value's unsafe characters become '-')."""
    parts = []
    for k, v in settings.items():
        text = repr(v) if isinstance(v, float) and not math.isfinite(v) else str(v)
        parts.append(_UNSAFE.sub("-", f"{k}={text}"))
    return "__".join(parts) or "base"


def split_values(text: str) -> list[str]:
    """``"1,2,[3,4],'a,b'"`` → ``['1', '2', '[3,4]', "'a,b'"]``: commas inside brackets or
    quotes do not split."""
    out, depth, quote, cur = [], 0, None, []
    for ch in text:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        elif ch == "," and depth == 0:
            out.append("".join(cur).strip())
            cur = []
            continue
        cur.append(ch)
    out.append("".join(cur).strip())
    return out


def parse_vary(items) -> dict:
    """``["resolution.coef_h=0.92,1.0,1.3", …]`` → {key: [values]} (values as Python literals,
    else text). A key given twice, an empty value or a value given twice is a ``CaseError``."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise CaseError("--vary", item, "expected KEY=V1,V2,…, e.g. resolution.coef_h=0.92,1.0,1.3")
        k, text = (s.strip() for s in item.split("=", 1))
        values = split_values(text)
        if not k or any(v == "" for v in values):
            raise CaseError("--vary", item, "a key and values without empty entries are needed")
        if k in out:
            raise CaseError("--vary", k, "varied twice: give all its values in one --vary")
        out[k] = [parse_value(v) for v in values]
    return out


def _distinct(source: str, key: str, values: list) -> None:
    """A grid's (or one-at-a-time) values of a key must differ: the same point twice is a slip."""
    seen = []
    for v in values:
        if v in seen:
            raise CaseError(source, key, f"the value {v!r} is given twice")
        seen.append(v)


#: Keys of a sweep file (and what each holds).
SWEEP_KEYS = {"case": "the case: a built-in name or a TOML file (relative to the sweep file)",
              "vary": "table: key → list of values",
              "zip": "true: pair the lists instead of a full grid",
              "one_at_a_time": "true: the base point (first values) and each key varied alone from it",
              "set": "table: dotted case key → value for every point",
              "resolution": "a resolution variant for every point", "scheme": "a scheme variant",
              "domain": "a domain variant", "end_time": "end time [s] of every point",
              "quantities": "list of texts: tabulate only the report rows whose name holds one"}


def read_sweep_file(path: str | Path) -> Plan:
    """A sweep file (TOML) → ``Plan``. Example::

        case = "hsiao_lin2010"
        domain = "short"
        end_time = 8.0
        [vary]
        "resolution.coef_h" = [0.92, 1.0, 1.3]
        "eos.coef_sound" = [10, 15]

    Every problem is a ``CaseError`` naming the file and the key."""
    path = Path(path)
    file = str(path)
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise CaseError(file, "", f"cannot read: {err.strerror or err}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise CaseError(file, "", f"not valid TOML: {err}") from None
    for k in raw:
        if k not in SWEEP_KEYS:
            raise CaseError(file, k, f"unknown key (a sweep file has: {', '.join(SWEEP_KEYS)})")
    case = raw.get("case")
    if not isinstance(case, str) or not case:
        raise CaseError(file, "case", "required: a built-in case name or a case file")
    if case.endswith(".toml") and not Path(case).is_absolute():
        case = str(path.parent / case)
    vary = raw.get("vary")
    if not isinstance(vary, dict) or not vary:
        raise CaseError(file, "vary", "required: a table of key = [values]")
    vary = _flat(vary)
    for k, v in vary.items():
        if not isinstance(v, list) or not v:
            raise CaseError(file, f"vary.{k}", f"must be a list of values, got {v!r}")
    sets = raw.get("set", {})
    if not isinstance(sets, dict):
        raise CaseError(file, "set", "must be a table of dotted case keys")
    variants = {}
    for key in VARIANT_KEYS:
        if key in raw:
            if not isinstance(raw[key], str):
                raise CaseError(file, key, f"must be a variant name, got {raw[key]!r}")
            variants[VARIANT_KEYS[key]] = raw[key]
    end = raw.get("end_time")
    if end is not None and not (isinstance(end, (int, float)) and not isinstance(end, bool)
                                and math.isfinite(end) and end > 0):
        raise CaseError(file, "end_time", f"must be a finite number of seconds > 0, got {end!r}")
    zp, each = raw.get("zip", False), raw.get("one_at_a_time", False)
    for k, v in (("zip", zp), ("one_at_a_time", each)):
        if not isinstance(v, bool):
            raise CaseError(file, k, f"must be true or false, got {v!r}")
    qs = raw.get("quantities", [])
    if not (isinstance(qs, list) and all(isinstance(q, str) and q for q in qs)):
        raise CaseError(file, "quantities", "must be a list of texts")
    plan = Plan(case, dict(vary), zp, _flat(sets), variants, None if end is None else float(end), qs, file, each)
    plan.check_keys()
    try:
        plan.points()  # the design itself: lists of one length for zip, no value twice in a grid
    except CaseError as err:
        raise CaseError(file, f"vary.{err.key}" if err.key in plan.vary else err.key, err.reason) from None
    return plan


def _flat(table: dict, prefix: str = "") -> dict:
    """``{"scheme": {"cfl": 0.2}}`` (TOML's reading of an unquoted dotted key) →
    ``{"scheme.cfl": 0.2}``."""
    out = {}
    for k, v in table.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out
