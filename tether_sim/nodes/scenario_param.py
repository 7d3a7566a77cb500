"""The scenario every node of a run loads: parameter ``scenario`` (preset name or YAML file) and
``overrides`` (``key.path=value`` strings, as `tether run --set`), so a node started by hand
resolves exactly the scenario `tether launch` gave the others."""
from rclpy.node import Node

from tether_sim.scenario import Scenario, load_scenario


def declare_scenario(node: Node, default: str = '') -> Scenario:
    scenario = node.declare_parameter('scenario', default).value
    overrides = node.declare_parameter('overrides', ['']).value
    if not scenario:
        raise SystemExit(f'{node.get_name()}: parameter scenario is required '
                         '(a preset name, see `tether scenarios`, or a YAML file)')
    return load_scenario(scenario, [o for o in overrides if o])


def controller_names(scenario: Scenario) -> tuple[str, ...]:
    """Node names the simulator waits for in lockstep: one controller node per law, named after it."""
    return tuple(entry['law'] for entry in scenario['control']['controllers'])
