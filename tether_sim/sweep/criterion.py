"""The steady-spin criterion of section 5.9.5: after start-up the ring keeps its shape.

Section 5.9.5 calls a spin steady when "the tethers do not have slacking/snapping interaction
problems and keep the formation integrity intact". Tested here as: the largest deviation of any
tether's length from its own mean after start-up stays within ``max_deviation`` (1 %) of that
mean. docs/sweeps.md gives the measurements behind the choice:

- a taut, steadily spinning ring breathes by about 1e-5 of its length (a stretch of ~0.1 m on
  10 km, modulated by gravity gradient); a ring whose tethers slacken and snap loses its shape
  and deviates by 10-100 %. The 1 % threshold sits in the gap between the two;
- "no tether is ever slack" cannot serve: the start-up ringing dips below rho_o by centimetres
  in every run, inside the Kumar range or not, so it rejects all of them (``ever_slack`` is
  kept in the results to show it).
"""
from dataclasses import dataclass

from ..core.batch import LengthStatistics


@dataclass(frozen=True)
class SteadySpinCriterion:
    startup_s: float = 3000.0
    max_deviation: float = 0.01

    def is_steady(self, row: dict) -> bool | None:
        """Steady spin for a recorded run; None for a run that could not be set up."""
        if row.get('error'):
            return None
        return bool(row['max_deviation'] <= self.max_deviation)


def measures(stats: LengthStatistics) -> list[dict]:
    """The per-run numbers a sweep records, one dict per scenario of the batch."""
    dev = stats.max_relative_deviation()
    slack = stats.slack_fraction.max(axis=1)
    lo, hi, mean = stats.minimum.min(axis=1), stats.maximum.max(axis=1), stats.mean.mean(axis=1)
    return [{'max_deviation': float(dev[b]), 'ever_slack': bool(stats.ever_slack[b]),
             'slack_fraction_max': float(slack[b]), 'length_min_m': float(lo[b]),
             'length_max_m': float(hi[b]), 'length_mean_m': float(mean[b])}
            for b in range(len(dev))]
