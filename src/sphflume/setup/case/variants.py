"""Case variants and overrides: dotted keys set on the raw case before validation
(``resolution.dx = 0.005``, ``wavemakers.0.x``), and the named variant tables a case file
defines (``[resolutions.thesis]``, ``[schemes.thesis]``, ``[domains.short]``)."""
from __future__ import annotations

import ast
import copy

from sphflume.setup.case.schema import CaseError


def parse_value(text: str):
    """A value given on a command line or in a list: a Python literal (``0.01``, ``true`` is
    text, ``True``, ``[0, 1]``), else the text itself (``"wendland_c2"``)."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def _apply_overrides(raw: dict, overrides: dict | None, file: str) -> dict:
    """Set dotted keys; a number selects a list item: ``wavemakers.0.x``."""
    raw = copy.deepcopy(raw)
    for dotted, value in (overrides or {}).items():
        keys = dotted.split(".")
        node = raw
        for k in keys[:-1]:
            if isinstance(node, list):
                if not (k.isdigit() and int(k) < len(node)):
                    raise CaseError(file, dotted, f"'{k}' is not an index of that list (0…{len(node) - 1})")
                node = node[int(k)]
            else:
                node = node.setdefault(k, {})
            if not isinstance(node, (dict, list)):
                raise CaseError(file, dotted, "cannot override inside a non-table value")
        last = keys[-1]
        if isinstance(node, list):
            if not (last.isdigit() and int(last) < len(node)):
                raise CaseError(file, dotted, f"'{last}' is not an index of that list (0…{len(node) - 1})")
            node[int(last)] = value
        elif value == UNSET:
            node.pop(last, None)
        else:
            node[last] = value
    return raw


#: An override value that removes the key (a variant that drops an option of the base case).
UNSET = "__unset__"


#: Variant groups a case file may define: tables of dotted overrides, picked by name.
VARIANT_GROUPS = ("resolutions", "schemes", "domains")


def _apply_variants(raw: dict, chosen: dict | None, file: str) -> dict:
    """Pop the variant tables ([resolutions.preview], [schemes.thesis], …) and apply the chosen
    ones (a group's first variant when none is chosen); unknown names are a CaseError."""
    raw = dict(raw)
    chosen = dict(chosen or {})
    applied = {}
    for group in VARIANT_GROUPS:
        table = raw.pop(group, None)
        want = chosen.pop(group, None)
        if table is None:
            if want is not None:
                raise CaseError(file, group, f"this case defines no {group} (asked for '{want}')")
            continue
        if not isinstance(table, dict) or not table or not all(isinstance(v, dict) for v in table.values()):
            raise CaseError(file, group, "must be tables of dotted overrides, e.g. [resolutions.preview]")
        name = want if want is not None else next(iter(table))
        if name not in table:
            raise CaseError(file, group, f"no variant '{name}' (this case has: {', '.join(table)})")
        raw = _apply_overrides(raw, table[name], f"{file} [{group}.{name}]")
        applied[group] = name
    if chosen:
        raise CaseError(file, next(iter(chosen)), f"not a variant group (groups: {', '.join(VARIANT_GROUPS)})")
    if applied:
        raw["variants"] = applied
    return raw
