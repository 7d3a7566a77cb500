"""Programmed reels (section 6.2) as a lockstep controller node."""
import sys

from tether_control.nodes.controller import run_controller


def main(args=None) -> int:
    return run_controller('programmed_reels', args)


if __name__ == '__main__':
    sys.exit(main())
