"""Physical constants, SI. The dissertation's values (listing F.3, Vallado) in metres.

The dissertation works in km and canonical units (DU = one Earth radius); those appear only
where scenarios are read or results printed, through the helpers here.
"""
MU_EARTH = 3.986004415e14          # m^3/s^2 (Table 5.1)
R_EARTH = 6378.13655e3             # m, also the canonical distance unit DU (listing F.3)
J2 = 0.1082626925638815e-2         # listing F.3
DU = R_EARTH
KM = 1.0e3


def circular_speed(radius_m: float, mu: float = MU_EARTH) -> float:
    """Speed of a circular orbit of the given radius."""
    return (mu / radius_m) ** 0.5


def mean_motion(radius_m: float, mu: float = MU_EARTH) -> float:
    """Angular rate nu_dot of a circular orbit (eq 5.12 for a circular reference orbit)."""
    return (mu / radius_m ** 3) ** 0.5
