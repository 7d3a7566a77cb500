"""How faithfully a run follows the equations, or the MATLAB code of appendix F (docs/fidelity.md).

The scenario's ``fidelity`` section names each option; ``preset: seed`` sets them all as listing
F.3 did. The damper law and the J2 form live in the dynamics (scenario.build); this module
holds the options that shape the control loop: where laws are evaluated, how hard the
listing's thrusters push, and the listing's thruster bookkeeping. A model without a fidelity
section (the rigid body) runs as the physical preset says.
"""
from dataclasses import dataclass, field

import numpy as np

from .scenario import Scenario, ScenarioError
from .scenario.laws import build_laws
from .scenario.schema import FIDELITY_PRESETS

# Listing F.3 fires thrusters of K_spring * thresh (F_t = K_s Q_t, section 6.1.1); chapter VI
# states every F_t at the baseline stiffness of table 5.1, so Q_t = F_t / 20 N/m.
PUBLISHED_THRUST_STIFFNESS_N_PER_M = 20.0


@dataclass(frozen=True)
class Loop:
    """How the runner's loop calls the laws: at each sampled instant (``sampled``), and/or at
    every integrator stage (``advance``: keyword arguments of the formation's ``advance``);
    ``counter`` is the listing's stage bookkeeping when it replaces the applied impulse."""

    sampled: bool = True
    advance: dict = field(default_factory=dict)
    counter: 'SeedStageCount | None' = None


@dataclass(frozen=True)
class Fidelity:
    damper_law: str
    control_evaluation: str
    delta_v_accounting: str
    reel_increment: str
    j2_form: str
    thruster_force: str

    @classmethod
    def of(cls, scenario: Scenario) -> 'Fidelity':
        """The scenario's resolved options; the seed bookkeeping needs stage evaluation."""
        f = scenario.data.get('fidelity', FIDELITY_PRESETS['physical'])
        fid = cls(f['damper_law'], f['control_evaluation'], f['delta_v_accounting'],
                  f['reel_increment'], f['j2_form'], f['thruster_force'])
        problems = []
        if not fid.stage_evaluated:
            if fid.reel_increment == 'per_stage':
                problems.append("fidelity.reel_increment: 'per_stage' with control_evaluation "
                                "'sampled'; allowed: per_stage only with integrator_stages")
            if fid.delta_v_accounting == 'seed_stage_count':
                problems.append("fidelity.delta_v_accounting: 'seed_stage_count' with "
                                "control_evaluation 'sampled'; allowed: seed_stage_count only with "
                                'integrator_stages (it counts stages)')
        if problems:
            raise ScenarioError(problems, scenario.source)
        return fid

    @property
    def stage_evaluated(self) -> bool:
        return self.control_evaluation == 'integrator_stages'

    @property
    def reels_per_stage(self) -> bool:
        return self.reel_increment == 'per_stage'

    def loop(self, laws, model) -> Loop:
        """The loop for ``laws`` on ``model`` (stage evaluation: a formation's, at its integrator step)."""
        if not self.stage_evaluated:
            return Loop()
        counter = SeedStageCount(laws, model.setup.dt) if self.delta_v_accounting == 'seed_stage_count' else None
        # Reels set per stage must not also move at the sampled instant.
        return Loop(sampled=not self.reels_per_stage, counter=counter,
                    advance={'stage_laws': laws, 'reels_per_stage': self.reels_per_stage, 'on_stage': counter})


def build_fidelity_laws(scenario: Scenario, model, fid: Fidelity) -> list:
    """The scenario's control laws, thrusting as ``fid.thruster_force`` says.

    ``seed_stiffness_scaled``: the listing's thrust K_s Q_t at this scenario's stiffness, so the
    "optimized" tethers of table 6.2 (K_s = 0.2 N/m) fire 0.02 N where the text says 2 N.
    """
    entries = scenario['control']['controllers']
    if fid.thruster_force == 'seed_stiffness_scaled':
        scale = scenario['tether']['stiffness'] / PUBLISHED_THRUST_STIFFNESS_N_PER_M
        entries = [dict(e, thrust_n=e['thrust_n'] * scale) if 'thrust_n' in e else e for e in entries]
    return build_laws(scenario, model, entries)


class SeedStageCount:
    """Listing F.3's thruster bookkeeping, observing every integrator stage.

    The listing fires thrusters inside its equations of motion, adds 2 to ``num_firings`` for
    every firing pair at every RK4 stage, and reports total_delta_V = num_firings F_t / m dt:
    each stage's firing is charged a whole step. ``num_firings`` and ``delta_v`` are those two
    numbers (delta_v generalised to unequal masses as F_t (1/m_i + 1/m_j) dt per pair-stage).
    Laws that fire thruster pairs expose ``firing(length, unstretched)`` and ``thrust_n``.
    """

    def __init__(self, laws, dt: float):
        self.pair_laws = [law for law in laws if hasattr(law, 'firing')]
        self.dt = dt
        self.num_firings = 0
        self.delta_v = 0.0

    def __call__(self, snap, thrust) -> None:
        for law in self.pair_laws:
            fire = law.firing(snap.tether_length, snap.unstretched_length)
            if fire.any():
                i, j = snap.tether_pairs[fire].T
                self.num_firings += 2 * int(fire.sum())
                self.delta_v += law.thrust_n * float(np.sum(1.0 / snap.masses[i] + 1.0 / snap.masses[j])) * self.dt

    def kernel_counts(self, firing_tethers: int, delta_v: float) -> None:
        """Take what the kernel counted while it asked this count's one law at every stage
        itself: the firing tethers summed over the stages, and delta_v after them (the same
        sums as ``__call__``, in the same order)."""
        self.num_firings += 2 * firing_tethers
        self.delta_v = delta_v
