"""The catalogue's chains (kinematics.chains.CATALOGUE) against their sources' statements, in every convention
each is given in: the numeric verdict (analyse_chain), the batch (analyse_chains, classify --chains-csv), the
chain document (classify --chain) and the certified oracle (planning.cuspidality_oracle, oracle --chains-csv).

The industrial arms' statement is the general theorem for parallel axes 2 and 3 (noncuspidal); their premise is
decided here from the parameters (kinematics.chains.structure). The transcriptions are checked independently:
every form of an arm places the wrist centre where its OPW form (mdh-opw) does, after the joint map between the
two sources' zero and sign conventions (MAP below; for the URDFs of opw_kinematics' own arms the map is
opw_kinematics' ``sign_corrections`` and ``offsets``), and the OPW forms equal opw_kinematics' ``forward``.
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from cuspidal.cli import main
from kinematics.chains import (CATALOGUE, DHChain, MDHChain, POEChain, analyse_chain, analyse_chains, chain_forward, chain_frames,
                               chain_structure, to_mdh)
from kinematics.chains.arm_limits import JOINT_MAPS
from planning import cuspidality_oracle
from planning.budget import OracleBudget

#: FK of two forms of one arm agree to this, relative to the chain's length scale (pure transcription: exact).
TOL_FK = 1e-12
#: The oracle's budget: a few seconds per chain, no optimisation of the witness path.
BUDGET = OracleBudget(time_limit=5.0, optimize=False)
#: opw_kinematics' --time-limit for the CLI batch (seconds per chain).
CLI_TIME_LIMIT = "5"

STATED = [n for n, e in CATALOGUE.items() if e.cuspidal is not None]
FORMS = [(n, label) for n in STATED for label in CATALOGUE[n].conventions()]
INDUSTRIAL = [n for n in STATED if CATALOGUE[n].industrial]
INDUSTRIAL_FORMS = [(n, label) for n, label in FORMS if n in INDUSTRIAL]

# Joint map of each form to the arm's mdh-opw form: q_opw = sign * q + quarter * pi/2 (the catalogue's data,
# kinematics.chains.arm_limits.JOINT_MAPS, which maps the arms' joint limits between forms; checked here by FK).
MAP = {(name, label): m for name, forms in JOINT_MAPS.items() for label, m in forms.items()}
# opw_kinematics' parameter sets (opw_parameters_examples.h): a1, a2, b, c1, c2, c3 (c4 is beyond the wrist)
OPW = {"abb-irb2400": (0.100, -0.135, 0.000, 0.615, 0.705, 0.755),
       "kuka-kr6-r700-sixx": (0.025, -0.035, 0.000, 0.400, 0.315, 0.365),
       "fanuc-r2000ib-200r": (0.720, -0.225, 0.000, 0.600, 1.075, 1.280),
       "staubli-tx40": (0.000, 0.000, 0.035, 0.320, 0.225, 0.225)}


def _configurations(n: int = 40, seed: int = 15) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, 3))


def _length(chain) -> float:
    """A length scale of any form (its canonical MDH form's: sum of |d|, |r| and |point|)."""
    return to_mdh(chain).length_scale


def _stated_verdict(name: str) -> str:
    return "cuspidal" if CATALOGUE[name].cuspidal else "noncuspidal"


def _document(chain) -> dict:
    """The classify/oracle --chain JSON document of a form, in its own convention (no base: none of them has one)."""
    if isinstance(chain, POEChain):
        return {"convention": "poe", "H": chain.H.tolist(), "P": chain.P.tolist()}
    assert np.array_equal(chain.base, np.eye(4))
    keys = ("alpha", "d", "r", "theta_offset") if isinstance(chain, MDHChain) else ("a", "alpha", "d", "theta_offset")
    return {"convention": "mdh" if isinstance(chain, MDHChain) else "dh", "point": chain.point.tolist(),
            "joints": [{k: float(getattr(chain, k)[j]) for k in keys} for j in range(3)]}


def _csv_row(chain) -> str:
    """The --chains-csv row (alpha2, d2, r2, alpha3, d3, r3, d4, r4) of a chain: its canonical MDH form with the
    base and frame 1 moved onto joint 1 (a rigid motion), the joint offsets taken into q2, q3 and the point turned
    about axis 3 into (d4, 0, r4) (q3 + atan2(py, px)): the same chain up to base and joint origins."""
    m = to_mdh(chain)
    p = m.point
    return ",".join(repr(float(v)) for v in (m.alpha[1], m.d[1], m.r[1], m.alpha[2], m.d[2], m.r[2],
                                             np.hypot(p[0], p[1]), p[2]))


def _run(argv: list[str]) -> tuple[int, list[dict]]:
    out = io.TextIOWrapper(io.BytesIO(), encoding="utf-8")
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        status = main(argv)
    out.flush()
    return status, [json.loads(line) for line in out.buffer.getvalue().decode().splitlines() if line.startswith("{")]


# ---- the catalogue itself -------------------------------------------------------------------------------------

def test_the_catalogue_holds_twenty_stated_chains_ten_of_them_industrial_in_two_conventions_or_more():
    assert len(STATED) >= 20 and len(INDUSTRIAL) >= 10
    for name in INDUSTRIAL:
        forms = CATALOGUE[name].conventions()
        assert len(forms) >= 2, name
        assert isinstance(CATALOGUE[name].chain, MDHChain) and any(c is CATALOGUE[name].chain for c in forms.values())
        assert all(src for _, _, src in CATALOGUE[name].forms), name


@pytest.mark.parametrize("name,label", INDUSTRIAL_FORMS)
def test_industrial_premise_is_decided_from_the_parameters(name, label):
    # the theorem's premise: axes 2 and 3 parallel; and the chains the 3R analysis takes: axes 1 and 2 neither
    # parallel nor meeting, det(J) not identically zero
    s = chain_structure(CATALOGUE[name].conventions()[label])
    assert CATALOGUE[name].theorem and CATALOGUE[name].cuspidal is False
    assert s.axes_23_parallel and not s.axes_23_coincide and not s.point_on_axis_3
    assert s.shoulder_reason is None and s.degenerate_reason is None


# ---- transcriptions, checked against each other and against opw_kinematics' forward ------------------------------

@pytest.mark.parametrize("name,label", sorted(MAP))
def test_every_form_of_an_arm_places_the_wrist_centre_where_its_opw_form_does(name, label):
    forms = CATALOGUE[name].conventions()
    sign, quarter = (np.array(v, dtype=float) for v in MAP[(name, label)])
    q = _configurations()
    ref = forms["mdh-opw"]
    gap = np.abs(chain_forward(forms[label], q) - chain_forward(ref, sign * q + quarter * np.pi / 2)).max()
    assert gap <= TOL_FK * ref.length_scale


def test_every_industrial_form_but_the_reference_has_a_joint_map():
    assert {(n, label) for n, label in INDUSTRIAL_FORMS if label not in ("mdh-opw", "poe-opw")} == set(MAP)


@pytest.mark.parametrize("name", sorted(OPW))
def test_opw_forms_are_opw_kinematics_forward(name):
    # opw_kinematics_impl.h, forward(): the wrist centre (cx0, cy0, cz0), written out from the source
    a1, a2, b, c1, c2, c3 = OPW[name]
    q = _configurations()
    psi3, k = np.arctan2(a2, c3), np.hypot(a2, c3)
    cx1 = c2 * np.sin(q[:, 1]) + k * np.sin(q[:, 1] + q[:, 2] + psi3) + a1
    cz1 = c2 * np.cos(q[:, 1]) + k * np.cos(q[:, 1] + q[:, 2] + psi3)
    C = np.stack([cx1 * np.cos(q[:, 0]) - b * np.sin(q[:, 0]), cx1 * np.sin(q[:, 0]) + b * np.cos(q[:, 0]), cz1 + c1], -1)
    for label in ("mdh-opw", "poe-opw"):
        chain = CATALOGUE[name].conventions()[label]
        assert np.abs(chain_forward(chain, q) - C).max() <= TOL_FK * _length(chain), label


@pytest.mark.parametrize("name,label", [(n, label) for n, label in INDUSTRIAL_FORMS
                                        if isinstance(CATALOGUE[n].conventions()[label], DHChain)])
def test_dh_forms_are_the_standard_dh_product_of_the_table(name, label):
    # robotics-toolbox's standard DH link: Rot(z, theta) Trans(z, d) Trans(x, a) Rot(x, alpha); wrist centre (0, 0, d4)
    chain = CATALOGUE[name].conventions()[label]
    q = _configurations()
    T = np.broadcast_to(np.eye(4), (len(q), 4, 4))
    for j in range(3):
        theta = q[:, j] + chain.theta_offset[j]
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(chain.alpha[j]), np.sin(chain.alpha[j])
        A = np.zeros((len(q), 4, 4))
        A[:, 0] = np.stack([ct, -st * ca, st * sa, chain.a[j] * ct], -1)
        A[:, 1] = np.stack([st, ct * ca, -ct * sa, chain.a[j] * st], -1)
        A[:, 2, 1], A[:, 2, 2], A[:, 2, 3], A[:, 3, 3] = sa, ca, chain.d[j], 1.0
        T = T @ A
    p = T[:, :3, :3] @ chain.point + T[:, :3, 3]
    assert np.abs(chain_forward(chain, q) - p).max() <= TOL_FK * _length(chain)


@pytest.mark.parametrize("name,label", FORMS)
def test_csv_row_is_the_same_chain_up_to_base_and_joint_origins(name, label):
    # the wrist centre's distance to axis 1 and its height along it (frame 1 at q1 = 0), the row's q2, q3 shifted
    # by the form's MDH offsets and the turn of the point about axis 3
    chain = CATALOGUE[name].conventions()[label]
    m = to_mdh(chain)
    a2, d2, r2, a3, d3, r3, d4, r4 = (float(v) for v in _csv_row(chain).split(","))
    row = MDHChain(alpha=[0.0, a2, a3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4])
    q = _configurations()
    q[:, 0] = 0.0
    shift = np.array([0.0, m.theta_offset[1], m.theta_offset[2] + np.arctan2(m.point[1], m.point[0])])

    def cross_section(c, qq):
        frames, p = chain_frames(c, qq)
        F1 = frames[:, 0]  # frame 1 at q1 = 0: axis 1 is its z axis, the row's frame 0
        local = np.einsum("nji,nj->ni", F1[:, :3, :3], p - F1[:, :3, 3])
        return np.hypot(local[:, 0], local[:, 1]), local[:, 2]

    for got, want in zip(cross_section(row, q + shift), cross_section(m, q)):
        assert np.abs(got - want).max() <= TOL_FK * _length(chain)


# ---- the verdicts: numeric, batch, document, oracle ----------------------------------------------------------

@pytest.mark.parametrize("name,label", FORMS)
def test_numeric_verdict_is_the_statement(name, label):
    a = analyse_chain(CATALOGUE[name].conventions()[label])
    assert a.cuspidal == CATALOGUE[name].cuspidal, (len(a.cusps), [(c.rho, c.z) for c in a.cusps])


@pytest.fixture(scope="module")
def shuffled_batch():
    """analyse_chains over every form of every stated chain, in a seeded shuffled order: {(name, label): row}."""
    order = np.random.default_rng(20221).permutation(len(FORMS))
    keys = [FORMS[i] for i in order]
    counts = analyse_chains([CATALOGUE[n].conventions()[label] for n, label in keys])
    return {key: i for i, key in enumerate(keys)}, counts


@pytest.mark.parametrize("name,label", FORMS)
def test_batch_row_is_the_statement_and_the_single_chain(name, label, shuffled_batch):
    chain = CATALOGUE[name].conventions()[label]
    index, counts = shuffled_batch
    i = index[(name, label)]
    alone = analyse_chains([chain])
    single = analyse_chain(chain)
    assert counts.error[i] is None and alone.error[0] is None
    assert bool(counts.cuspidal[i]) == bool(alone.cuspidal[0]) == CATALOGUE[name].cuspidal
    assert int(counts.cusps[i]) == int(alone.cusps[0]) == len(single.cusps)


@pytest.mark.parametrize("name,label", FORMS)
def test_classify_chain_document_gives_the_statement(name, label, tmp_path):
    path = tmp_path / "chain.json"
    path.write_text(json.dumps(_document(CATALOGUE[name].conventions()[label])))
    status, records = _run(["classify", "--chain", str(path), "--json"])
    assert status == 0 and len(records) == 1
    assert records[0]["numeric"]["cuspidal"] == CATALOGUE[name].cuspidal


@pytest.fixture(scope="module")
def csv_records(tmp_path_factory):
    """classify and oracle --chains-csv over the rows of every form of every stated chain (one file, FORMS order)."""
    path = tmp_path_factory.mktemp("published") / "chains.csv"
    path.write_text("\n".join(["alpha2,d2,r2,alpha3,d3,r3,d4,r4"]
                              + [_csv_row(CATALOGUE[n].conventions()[label]) for n, label in FORMS]) + "\n")
    _, classified = _run(["classify", "--chains-csv", str(path), "--json"])
    _, oracle = _run(["oracle", "--chains-csv", str(path), "--json", "--seed", "0", "--time-limit", CLI_TIME_LIMIT])
    return classified, oracle


@pytest.mark.parametrize("name,label", FORMS)
def test_chains_csv_rows_give_the_statement_in_classify_and_oracle(name, label, csv_records):
    classified, oracle = csv_records
    assert len(classified) == len(oracle) == len(FORMS)
    i = FORMS.index((name, label))
    assert classified[i]["numeric"]["cuspidal"] == CATALOGUE[name].cuspidal, classified[i]
    assert oracle[i]["verdict"] == _stated_verdict(name), oracle[i].get("evidence")


@pytest.mark.parametrize("name,label", FORMS)
def test_oracle_gives_the_statement(name, label):
    result = cuspidality_oracle(CATALOGUE[name].conventions()[label], seed=0, budget=BUDGET)
    assert result.verdict == _stated_verdict(name), result.evidence
    if CATALOGUE[name].cuspidal:
        assert result.witness is not None and result.witness.certified
