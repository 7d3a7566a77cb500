"""A controller node: the scenario's law for one scheme, answering every step in lockstep.

The node is named after its law (the simulator waits for that name), loads the same scenario
as the simulator (parameters ``scenario`` and ``overrides``), builds the law exactly as the
in-process runner does, and publishes one command per step stamped with the snapshot's stamp.
Any other process speaking the same topics under the same node name can take its place.
"""
from tether_control.laws.factory import build_law
from tether_msgs_py import conversions as cv
from tether_sim.nodes.controller_loop import ControllerLoop
from tether_sim.nodes.runtime import make_node, node_main
from tether_sim.nodes.scenario_param import declare_scenario

OUTPUTS = {'thruster_half_spring': (cv.THRUST,), 'programmed_reels': (cv.REELS,),
           'constant_tension': (cv.REELS,), 'precession_torque': (cv.TORQUE,)}
# precession_torque torques the rigid body, but pushes a formation's bodies (equivalent forces).
FORMATION_OUTPUTS = OUTPUTS | {'precession_torque': (cv.THRUST,)}


class Controller:
    def __init__(self, law_name: str):
        self.node = make_node(law_name, use_sim_time=True)
        scenario = declare_scenario(self.node)
        entries = [e for e in scenario['control']['controllers'] if e['law'] == law_name]
        if not entries:
            raise SystemExit(f'{law_name}: scenario {scenario.name} has no {law_name} controller '
                             f'(control.controllers: {[e["law"] for e in scenario["control"]["controllers"]]})')
        outputs = FORMATION_OUTPUTS if scenario['model'] == 'formation' else OUTPUTS
        self.loop = ControllerLoop(self.node, build_law(entries[0], scenario), outputs[law_name])

    def run(self) -> int:
        return self.loop.run()


def run_controller(law_name: str, args=None) -> int:
    return node_main(lambda: Controller(law_name), args)
