"""`tether sweep SPEC`: run a sweep spec, print its steady-spin boundaries."""
import json
import os
import sys
from pathlib import Path

from .backend import local_backend
from .run import run_sweep
from .spec import load_spec


def _fmt(v) -> str:
    return '   open' if v is None else f'{v:+7.3f}'


def run_command(args) -> int:
    spec = load_spec(args.spec)
    out = Path(args.out or Path('runs') / 'sweeps' / spec.name)
    workers = args.workers or os.cpu_count() or 1
    result = run_sweep(spec, out, local_backend(workers), progress=not args.quiet, plots=not args.no_plots)
    if args.json:
        keep = lambda e: {k: v for k, v in e.items() if k != 'brackets'}  # noqa: E731
        json.dump({'boundaries': [keep(e) for e in result.boundaries]}, sys.stdout)
        sys.stdout.write('\n')
        return 0
    print(f'sweep {spec.name}: {len(result.rows)} runs; steady spin outside the SR range below')
    print('  ' + ', '.join(f'{k} {v}' for k, v in result.conditions.items()))
    print('  cone_angle_deg   sr_low  sr_high   centre')
    for e in result.boundaries:
        centre = None if None in (e['sr_low'], e['sr_high']) else 0.5 * (e['sr_low'] + e['sr_high'])
        print(f"  {e['cone_angle_deg']:14g}  {_fmt(e['sr_low'])}  {_fmt(e['sr_high'])}  {_fmt(centre)}")
    print(f'outputs in {out}/ (results.jsonl, results.csv, boundaries.json'
          + (', plots/*.png)' if 'plots' in result.paths else ')'))
    return 0
