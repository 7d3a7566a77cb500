"""Precession torque (section 6.3) as a lockstep controller node: a torque on the rigid body, thrust on a formation."""
import sys

from tether_control.nodes.controller import run_controller


def main(args=None) -> int:
    return run_controller('precession_torque', args)


if __name__ == '__main__':
    sys.exit(main())
