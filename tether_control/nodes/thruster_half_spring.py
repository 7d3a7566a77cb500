"""Thrusters as half-springs (section 6.1) as a lockstep controller node."""
import sys

from tether_control.nodes.controller import run_controller


def main(args=None) -> int:
    return run_controller('thruster_half_spring', args)


if __name__ == '__main__':
    sys.exit(main())
