"""Integrator throughput of the 3-body baseline (tethers_lp40) in-process: RK4 steps per second.

Prints figures; asserts nothing. Run: .venv/bin/python bench/core_throughput.py
"""
import time

from tether_sim.core.simulation import FormationSimulation
from tether_sim.scenario import load_scenario
from tether_sim.scenario.build import build_formation


def rk4_steps_per_second(name: str, steps: int = 20000, repeats: int = 3) -> float:
    setup = build_formation(load_scenario(name, [f'duration={steps}']))
    best = 0.0
    for _ in range(repeats):
        sim = FormationSimulation(setup)
        t0 = time.perf_counter()
        while not sim.done:
            sim.advance()
        best = max(best, sim.step * sim.substeps / (time.perf_counter() - t0))
    return best


if __name__ == '__main__':
    for name in ('tethers_lp40', 'full_springs_lp40', 'free_flight_lp40'):
        print(f'{name:20s} {rk4_steps_per_second(name):10,.0f} RK4 steps/s (best of 3, 20,000 steps, '
              'snapshot per step included)')
