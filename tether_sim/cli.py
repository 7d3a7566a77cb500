"""The `tether` command: run scenarios in-process, list presets, and (with ROS) launch them."""
import argparse
import json
import sys
from pathlib import Path

from .scenario import ScenarioError, list_presets, load_scenario

DEMO_SCENARIO = 'half_spring_lp40'


def _format_value(v) -> str:
    if isinstance(v, list):
        return '[' + ', '.join(_format_value(x) for x in v) + ']'
    if isinstance(v, float):
        return f'{v:.6g}'
    return str(v)


def print_metrics(summary: dict, stream=sys.stdout) -> None:
    stream.write(f"scenario {summary['scenario']}: {summary['steps']} steps, {summary['duration_s']:g} s\n")
    width = max(len(k) for k in summary['metrics'])
    for k, v in summary['metrics'].items():
        stream.write(f'  {k:<{width}}  {_format_value(v)}\n')


def cmd_run(args) -> int:
    from .outputs import summary, write_outputs
    from .runner import run_formation
    scenario = load_scenario(args.scenario, args.set)
    result = run_formation(scenario, progress=not args.quiet)
    out = Path(args.out or Path('runs') / scenario.name)
    paths = write_outputs(result, out, plots=not args.no_plots)
    s = summary(result) | {'outputs': paths}
    if args.json:
        json.dump(s, sys.stdout)
        sys.stdout.write('\n')
    else:
        print_metrics(s)
        print(f'outputs in {out}/ (series.npz, metrics.json, scenario.yaml'
              + (', plots/*.png)' if 'plots' in paths else ')'))
    return 0


def cmd_scenarios(args) -> int:
    if args.schema:
        from .scenario.docs import schema_markdown
        sys.stdout.write(schema_markdown())
        return 0
    presets = list_presets()
    width = max(len(n) for n in presets)
    for name, desc in presets.items():
        print(f'{name:<{width}}  {desc}')
    return 0


def cmd_demo(args) -> int:
    args.scenario, args.set, args.json = DEMO_SCENARIO, [], False
    args.out, args.no_plots, args.quiet = args.out or 'runs/demo', False, False
    return cmd_run(args)


def cmd_reproduce(args) -> int:
    from .reproduce.cases import reproduce
    from .reproduce.report import DOC_PATH, as_json, as_text, validation_markdown
    try:
        rows = reproduce(args.only, jobs=args.jobs)
    except KeyError as e:
        sys.stderr.write(f'error: {e.args[0]}\n')
        return 2
    sys.stdout.write(as_json(rows) + '\n' if args.json else as_text(rows))
    if not args.only and DOC_PATH.parent.is_dir():   # a partial table must not replace the report
        DOC_PATH.write_text(validation_markdown(rows))
        sys.stderr.write(f'wrote {DOC_PATH}\n')
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog='tether', description=(
        'Tethered satellite formation testbed (after K. A. Vogel, AFIT). Runs scenarios in-process '
        'or as ROS 2 node suites, and analyses their results.'))
    sub = p.add_subparsers(dest='command', required=True, metavar='COMMAND')

    r = sub.add_parser('run', help='run a scenario in-process (no ROS) and write series, metrics, plots',
                       description='Integrate a scenario in-process with its control laws; write '
                       'series.npz, metrics.json, scenario.yaml and PNG plots to --out; print the metrics.')
    r.add_argument('scenario', help='preset name (see `tether scenarios`) or path to a YAML file')
    r.add_argument('--set', action='append', default=[], metavar='KEY.PATH=VALUE',
                   help='override a scenario field, e.g. --set duration=600 --set tether.stiffness=2; '
                   'repeatable; values are parsed as YAML')
    r.add_argument('--out', help='output directory (default runs/SCENARIO)')
    r.add_argument('--json', action='store_true', help='print the summary as one JSON object on stdout, '
                   'nothing else there')
    r.add_argument('--no-plots', action='store_true', help='skip the PNG figures')
    r.add_argument('--quiet', action='store_true', help='no progress line on stderr')
    r.set_defaults(func=cmd_run)

    s = sub.add_parser('scenarios', help='list the preset scenarios, one line each')
    s.add_argument('--schema', action='store_true', help='print the scenario schema as Markdown')
    s.set_defaults(func=cmd_scenarios)

    v = sub.add_parser('reproduce', help="the dissertation's published numbers beside seed and physical runs",
                       description='Run every published case with the seed fidelity (as the MATLAB code '
                       'of appendix F did it) and the default physical fidelity; print one table (case, '
                       'quantity, published, seed, physical, relative difference, why they differ) and '
                       'write docs/validation.md from it (full runs only).')
    v.add_argument('--json', action='store_true', help='print {"rows": [...]} on stdout instead of the table')
    v.add_argument('--only', action='append', metavar='CASE', help='run only this case (repeatable); '
                   'docs/validation.md is then left alone')
    v.add_argument('--jobs', type=int, default=1, help='worker processes for the runs (default 1)')
    v.set_defaults(func=cmd_reproduce)

    d = sub.add_parser('demo', help=f'run the demo scenario ({DEMO_SCENARIO}) and say where its plots are')
    d.add_argument('--out', help='output directory (default runs/demo)')
    d.set_defaults(func=cmd_demo)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ScenarioError as e:
        sys.stderr.write(f'error: {e}\n')
        return 2
    except KeyboardInterrupt:
        sys.stderr.write('\ninterrupted\n')
        return 130


if __name__ == '__main__':
    sys.exit(main())
