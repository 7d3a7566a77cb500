"""Who is tied to whom: body lists and tether pairs for the dissertation's formations.

Geometry is given in the set-up b-frame (b1 toward body 1, b3 normal to the formation plane),
with lengths scaled by the tether length rho; ``initial_conditions`` places it in orbit.
"""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Topology:
    body_names: tuple[str, ...]
    tether_names: tuple[str, ...]
    pairs: np.ndarray          # (T, 2) int, r_ij = R_j - R_i (eq 5.50)
    unit_geometry: np.ndarray  # (N, 3) b-frame positions for rho = 1 (before CoM shift)
    kind: str

    @property
    def n_bodies(self) -> int:
        return len(self.body_names)

    @property
    def n_tethers(self) -> int:
        return len(self.tether_names)


def _ring_points(n: int, side: float = 1.0) -> np.ndarray:
    """n bodies evenly on a circle with chord (tether) length `side`, body 1 on b1.

    n = 3 gives eqs 5.32-5.34 (radius rho sqrt(3)/3); n = 6 gives eq 5.88 (radius rho).
    """
    radius = side / (2.0 * np.sin(np.pi / n))
    ang = 2.0 * np.pi * np.arange(n) / n
    return np.stack([radius * np.cos(ang), radius * np.sin(ang), np.zeros(n)], axis=1)


def _names(n: int) -> tuple[str, ...]:
    return tuple(f'sat{i + 1}' for i in range(n))


def _tether_name(names, i, j) -> str:
    return f'tether_{names[i]}_{names[j]}'


def _build(kind, names, pairs, geom) -> Topology:
    pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
    tnames = tuple(_tether_name(names, i, j) for i, j in pairs)
    return Topology(tuple(names), tnames, pairs, np.asarray(geom, float), kind)


def two_body() -> Topology:
    """Two masses on one tether along b1 (eq 5.1, 5.4-5.5)."""
    return _build('two_body', _names(2), [[0, 1]], [[0.5, 0, 0], [-0.5, 0, 0]])


def ring(n: int) -> Topology:
    """Closed ring of n bodies, tethers (1,2), (2,3), ..., (n,1) (eqs 5.32-5.34, 5.88)."""
    if n < 3:
        raise ValueError('a ring needs at least 3 bodies')
    pairs = [[i, (i + 1) % n] for i in range(n)]
    return _build('ring', _names(n), pairs, _ring_points(n))


def hub_and_spoke(n: int) -> Topology:
    """n peripheral bodies on spokes of length rho from a hub (section 5.6, eq 5.85).

    The hub is the last body, named 'hub'; spokes run hub -> body (r_4i = R_i - R_4).
    """
    names = _names(n) + ('hub',)
    geom = np.vstack([_ring_points(n, side=2.0 * np.sin(np.pi / n)), np.zeros((1, 3))])
    pairs = [[n, i] for i in range(n)]
    return _build('hub_and_spoke', names, pairs, geom)


def closed_hub_and_spoke(n: int) -> Topology:
    """Hub-and-spoke plus ring tethers between neighbours (section 5.8).

    Spokes have length rho; ring tethers have the chord length 2 rho sin(pi/n) (= rho for n = 6).
    """
    has = hub_and_spoke(n)
    ring_pairs = [[i, (i + 1) % n] for i in range(n)]
    pairs = np.vstack([np.asarray(ring_pairs), has.pairs])
    return _build('closed_hub_and_spoke', has.body_names, pairs, has.unit_geometry)


def custom(body_names, pairs, geometry) -> Topology:
    """Any formation: names, (i, j) index pairs and b-frame geometry for rho = 1."""
    return _build('custom', tuple(body_names), pairs, geometry)
