"""`tether reproduce`: each published row where the seed fidelity reproduces it, the report, and
the simulated thrusters-alone rows of its chapter_7 case (docs/formation_keeping.md)."""
import json

import pytest

from tether_sim.cli import main
from tether_sim.reproduce import runs
from tether_sim.reproduce.cases import (CASES, DISK_RADIUS_M, THREE_DAYS, THRUSTERS_ONLY, WITH_DRAG, reproduce,
                                        thrusters_only_rows)
from tether_sim.reproduce.report import DOC_PATH, KEYS, validation_markdown
from tether_sim.reproduce.runs import RunSpec

pytestmark = [pytest.mark.slow, pytest.mark.timeout(1800)]   # measured: over 600 s at a load of 14 on 2 cores

# Rows the seed fidelity cannot reproduce; each row's note says why.
NOT_REPRODUCIBLE = {
    ('free_flight', 'period difference P2 - P1, two-body periods of the initial state'),  # print truncated
    ('free_flight', 'period difference P2 - P1, eqs 5.70-5.71'),
    ('table_6_5', 'chapter VI summary: delta-V after 10,000 s'),   # 85 m/s matches no bookkeeping
    ('chapter_7', 'yearly delta-V, precession torque at 1.1 DU'),   # inherits the 85 m/s
}
# Chaotic firing patterns: a change of rounding anywhere moves them by more than the 3% band
# (their notes give the spread of two nudged runs), so either verdict is luck.
CHAOTIC = {('table_6_1_case_1', 'total delta-V'), ('table_6_1_case_2', 'total delta-V')}


@pytest.fixture(scope='module')
def rows():
    return reproduce(jobs=2)


@pytest.fixture(scope='module')
def thrusters_alone(rows):
    """The chapter_7 rows of the thrusters alone, from the runs ``rows`` made (cached here). The
    half-springs' yearly figures enter only the ratio rows: the published 1,935 stands in for the
    100,000 s runs of half_spring_optimized_lp40 (their own row checks those)."""
    return {r.quantity: r for r in thrusters_only_rows((1935.0, 1935.0))}


def test_every_case_contributes_rows(rows):
    assert {r.case for r in rows} == set(CASES)


def test_published_rows_reproduce_with_seed_fidelity(rows):
    judged = [r for r in rows if r.reproduced is not None and (r.case, r.quantity) not in CHAOTIC]
    failing = {(r.case, r.quantity) for r in judged if not r.reproduced}
    assert failing == NOT_REPRODUCIBLE
    for r in judged:
        assert r.note.startswith('NOT reproduced' if not r.reproduced else 'reproduced')
    assert all('chaotic' in r.note for r in rows if (r.case, r.quantity) in CHAOTIC)


def test_seed_and_physical_differ_where_the_listing_bookkeeping_enters(rows):
    by = {(r.case, r.quantity): r for r in rows}
    base = by[('half_spring_baseline', 'total delta-V')]
    assert base.physical > 2 * base.seed          # a 1 s sampled pair overshoots its dead band
    t65 = by[('table_6_5', 'thruster delta-V over 10,000 s')]
    assert t65.seed == pytest.approx(10 * t65.physical, rel=1e-12)
    ct = by[('constant_tension', 'share of the reel-in done at half an orbit')]
    assert ct.physical < 0.6 < ct.seed            # stated reel rate: only half way in by then


def test_validation_doc_is_current(rows):
    assert DOC_PATH.read_text() == validation_markdown(rows), 'regenerate with: tether reproduce'


def test_json_rows_have_the_documented_keys(capsys):
    assert main(['reproduce', '--only', 'table_6_6', '--json']) == 0
    out = json.loads(capsys.readouterr().out)
    assert [tuple(r) for r in out['rows']] == [KEYS] * 3
    assert out['rows'][0]['published'] == 154.65


def test_unknown_case_is_an_error(capsys):
    assert main(['reproduce', '--only', 'no_such_case']) == 2
    assert 'free_flight' in capsys.readouterr().err


def test_rows_are_simulated_and_shown_beside_sabol(thrusters_alone):
    for form in ('circular', 'projected circular'):
        leo = thrusters_alone[f'yearly delta-V, thrusters alone simulated: {form}, J2, 1.1 DU']
        assert leo.published == 695.4 and leo.reproduced is None and leo.seed == leo.physical
        # Sabol's nodal-spacing law, 38 m/s/yr per km of radius and satellite: the same order
        # (the equatorial orbit here; J2 only, no perigee or drag make-up).
        per_sat_per_km = leo.physical / 3 / (DISK_RADIUS_M / 1e3)
        assert 25.0 < per_sat_per_km < 40.0


def test_differential_drag_adds_little_at_638_km(thrusters_alone):
    """B differing by 0.005-0.01 m^2/kg: 1/2 rho v_rel^2 dB ~ 1e-8 m/s^2, ~0.3 m/s/yr per body,
    against ~200 for J2."""
    for preset in THRUSTERS_ONLY:
        j2, drag = (runs.result(RunSpec(preset, 'physical', o))['metrics']['delta_v_per_year_m_s']
                    for o in (THREE_DAYS, WITH_DRAG))
        assert 0.0 < drag - j2 < 0.003 * j2


def test_j2_cost_falls_as_the_fifth_power_of_the_radius(thrusters_alone):
    """Holding the reference against J2 takes ~ s n^2 rho with s ~ J2 (R_E/r)^2 and n^2 ~ r^-3:
    the yearly delta-V falls as r^-5, 6^5 = 7,776 from 1.1 to 6.6 DU (within 10%)."""
    for form in ('circular', 'projected circular'):
        leo = thrusters_alone[f'yearly delta-V, thrusters alone simulated: {form}, J2, 1.1 DU'].physical
        geo = thrusters_alone[f'yearly delta-V, thrusters alone simulated: {form}, J2, 6.6 DU'].physical
        assert leo / geo == pytest.approx(6.0 ** 5, rel=0.10)
        ratio = thrusters_alone[f'half-springs with optimized tethers over thrusters alone ({form}), 6.6 DU']
        assert ratio.seed == pytest.approx(1935.0 / geo)


def test_thirty_days_within_one_percent_of_the_radius(thrusters_alone):
    """The presets' 30 days with J2 (the runs behind the rows): tracking error under 1% of 5,774 m."""
    for preset in THRUSTERS_ONLY:
        spec = RunSpec(preset, 'physical')
        assert spec.scenario()['duration'] >= 30 * 86400
        m = runs.result(spec)['metrics']
        assert m['tracking_error_max_m'] < 0.01 * DISK_RADIUS_M
