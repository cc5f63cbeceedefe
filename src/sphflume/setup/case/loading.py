"""Loading a case: a built-in name or a TOML file → raw table → variants and overrides →
the validated :class:`~sphflume.setup.case.schema.Case`. Every error names the file, the key
and the reason, in one line (:class:`~sphflume.setup.case.schema.CaseError`)."""
from __future__ import annotations

import re
import tomllib
from importlib import resources
from pathlib import Path

from pydantic import ValidationError

from sphflume.setup.case.schema import Case, CaseError
from sphflume.setup.case.variants import _apply_overrides, _apply_variants


def builtin_cases() -> dict[str, str]:
    """Built-in case names → their one-line description."""
    out = {}
    for entry in sorted(resources.files("sphflume.cases").iterdir(), key=lambda p: p.name):
        if entry.name.endswith(".toml"):
            raw = tomllib.loads(entry.read_text())
            out[entry.name[:-5]] = raw.get("description", "")
    return out


#: "key[0].sub (label): " at the start of a message.
_LEADING_KEY = re.compile(r"([a-z_]+(?:\[\d+\])?(?:\.[a-z_0-9]+(?:\[\d+\])?)*)(?: \(([^)]*)\))?: ")


def _format_loc(loc: tuple, raw: dict) -> str:
    """Turn a pydantic error location into a dotted key, dropping union tags."""
    parts: list[str] = []
    node = raw
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
            node = node[item] if isinstance(node, list) and item < len(node) else None
            continue
        if isinstance(node, dict) and item not in node and node.get("type") == item:
            continue  # the discriminator tag pydantic inserts for tagged unions
        parts.append(("." if parts else "") + str(item))
        node = node.get(item) if isinstance(node, dict) else None
    return "".join(parts)


def case_from_dict(raw: dict, file: str = "<memory>", overrides: dict | None = None,
                   variants: dict | None = None) -> Case:
    """Validate a raw case dictionary (as read from TOML); raise :class:`CaseError` if wrong.

    ``variants`` picks, per group (``VARIANT_GROUPS``), one of the case's variant tables,
    applied before ``overrides``."""
    raw = _apply_variants(raw, variants, file)
    raw = _apply_overrides(raw, overrides, file)
    if "source" in raw:
        raise CaseError(file, "source", "reserved key; do not set it in a case file")
    try:
        return Case(**raw, source=str(file))
    except ValidationError as err:
        e = err.errors()[0]
        key, label = _format_loc(e["loc"], raw), ""
        msg = e["msg"].removeprefix("Value error, ")
        if msg.startswith("@"):  # a section's rule about one of its keys (schema._Strict)
            sub, msg = msg[1:].split(": ", 1)
            key = f"{key}.{sub}" if key else sub
        elif not key:  # a whole-case rule (Case._consistent) names its key first: "gauges[0] (WG1): …"
            m = _LEADING_KEY.match(msg)
            if m:
                key, label, msg = m.group(1), m.group(2) or "", msg[m.end():]
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        elif e["type"] == "missing" and e["loc"] and isinstance(e["loc"][-1], int):
            msg = f"the list is too short (item {e['loc'][-1]} is missing)"
        elif e["type"] == "missing":
            msg = "required key is missing"
        elif e["type"].endswith(("_type", "_parsing")) and "input" in e:
            shown = repr(e["input"])
            msg = f"{msg} (got {shown if len(shown) <= 40 else shown[:37] + '…'})"
        elif e["type"] == "finite_number":
            msg = f"must be a finite number, got {e.get('input')!r}"
        elif e["type"] in ("literal_error", "union_tag_invalid"):
            msg = f"{msg} (got {e.get('input')!r})"
        more = f" (and {len(err.errors()) - 1} more problem(s))" if len(err.errors()) > 1 else ""
        raise CaseError(file, key, msg + more, label) from None
    except TypeError as err:  # e.g. a top-level key given as a non-table
        raise CaseError(file, "", str(err)) from None


def load_case(name_or_path: str | Path, overrides: dict | None = None, variants: dict | None = None) -> Case:
    """Load a built-in case by name, or a TOML case file by path, and validate it.

    ``overrides`` maps dotted keys to values (``{"resolution.dx": 0.005}``), applied before
    validation so that they are checked like the file itself.
    """
    text, file = _read(name_or_path)
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise CaseError(file, "", f"not valid TOML: {err}") from None
    return case_from_dict(raw, file, overrides, variants)


def _read(name_or_path: str | Path) -> tuple[str, str]:
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise CaseError(str(p), "", "no such case file")
        try:
            return p.read_text(encoding="utf-8"), str(p)
        except (OSError, UnicodeDecodeError) as err:
            raise CaseError(str(p), "", f"cannot read: {err}") from None
    entry = resources.files("sphflume.cases") / f"{name_or_path}.toml"
    if not entry.is_file():
        known = ", ".join(builtin_cases())
        raise CaseError(str(name_or_path), "", f"neither a case file nor a built-in case (built-in: {known})")
    return entry.read_text(encoding="utf-8"), f"<built-in {name_or_path}>"
