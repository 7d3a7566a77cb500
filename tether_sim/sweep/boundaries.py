"""Steady-spin boundaries in SR at each cone angle: the SR range of figs 5.79 and 5.82.

Runs are grouped by everything swept except SR; in each group the band of unsteady spin runs
from its lowest to its highest unsteady SR. Each edge is bracketed by the neighbouring steady
and unsteady SRs; its estimate is the bracket's midpoint, and refinement runs more SRs inside
the brackets (several per round, so that one batch narrows every bracket at once).
"""
import numpy as np

from .criterion import SteadySpinCriterion
from .spec import CONE_FIELD, SR_FIELD


def _others(fields: list[str]) -> list[str]:
    return [f for f in fields if f not in (SR_FIELD, CONE_FIELD)]


def groups(rows: list[dict], fields: list[str]) -> list[tuple[tuple, list[dict]]]:
    """Runs by (cone angle, values of the other swept fields but SR), in ascending order."""
    out: dict[tuple, list[dict]] = {}
    for r in rows:
        key = (r['cone_angle_deg'],) + tuple(r['overrides'].get(f) for f in _others(fields))
        out.setdefault(key, []).append(r)
    return sorted(out.items(), key=lambda kv: tuple(np.inf if v is None else v for v in kv[0]))


def brackets(rows: list[dict], criterion: SteadySpinCriterion) -> tuple[tuple | None, tuple | None]:
    """((steady SR, unsteady SR) below the band, (unsteady SR, steady SR) above it); None where
    the band reaches the end of the SRs run, or where no run is unsteady."""
    runs = sorted((r['spin_rate_ratio'], criterion.is_steady(r)) for r in rows
                  if r['spin_rate_ratio'] is not None and criterion.is_steady(r) is not None)
    unsteady = [sr for sr, ok in runs if not ok]
    if not unsteady:
        return None, None
    first, last = unsteady[0], unsteady[-1]
    below = [sr for sr, ok in runs if ok and sr < first]
    above = [sr for sr, ok in runs if ok and sr > last]
    return ((below[-1], first) if below else None), ((last, above[0]) if above else None)


def boundaries(rows: list[dict], fields: list[str], criterion: SteadySpinCriterion) -> list[dict]:
    """One entry per group: cone_angle_deg, sr_low, sr_high (bracket midpoints; None if open),
    the brackets themselves, and any other swept field's value."""
    out = []
    for key, members in groups(rows, fields):
        low, high = brackets(members, criterion)
        entry = {'cone_angle_deg': key[0],
                 'sr_low': None if low is None else 0.5 * (low[0] + low[1]),
                 'sr_high': None if high is None else 0.5 * (high[0] + high[1])}
        entry.update(zip(_others(fields), key[1:]))
        entry['brackets'] = [low, high]
        out.append(entry)
    return out


def refinement(rows: list[dict], fields: list[str], criterion: SteadySpinCriterion,
               points: int) -> list[dict]:
    """Overrides of the next round: ``points`` evenly spaced SRs inside every open bracket."""
    out = []
    for _, members in groups(rows, fields):
        base = {k: v for k, v in members[0]['overrides'].items() if k != SR_FIELD}
        for bracket in brackets(members, criterion):
            if bracket is None:
                continue
            lo, hi = bracket
            for sr in lo + (hi - lo) * np.arange(1, points + 1) / (points + 1):
                out.append({**base, SR_FIELD: float(sr)})
    return out
