"""Shared helpers for the rigid-body tests: load a preset from config/scenarios."""
from pathlib import Path

import yaml

SCENARIOS = Path(__file__).resolve().parents[1] / 'config' / 'scenarios'


def preset(name: str) -> dict:
    return yaml.safe_load((SCENARIOS / f'{name}.yaml').read_text())
