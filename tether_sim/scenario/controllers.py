"""Validation of `control.controllers` entries, shared by every model's schema."""
from .fields import check_value, validate_section
from .schema import CONTROLLERS


def check_controller(c, i: int, problems: list[str]) -> dict:
    path = f'control.controllers[{i}]'
    if not isinstance(c, dict) or 'law' not in c:
        problems.append(f'{path}: {c!r} should be a mapping with a law: key; laws: ' + ', '.join(CONTROLLERS))
        return c if isinstance(c, dict) else {}
    law = check_value(CONTROLLERS['thruster_half_spring']['law'], c['law'], f'{path}.law', problems)
    if law not in CONTROLLERS:
        return c
    return validate_section(CONTROLLERS[law], c, path, problems)


def check_controllers(entries: list, problems: list[str]) -> list:
    out = [check_controller(c, i, problems) for i, c in enumerate(entries)]
    names = [c.get('law') for c in out]
    if len(set(names)) != len(names):
        problems.append(f'control.controllers: {names} names a law twice; allowed: each law once')
    return out
