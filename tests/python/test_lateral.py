"""The lateral studies from Python: the CLI's numbers, the keys of the errors."""

import json

import pytest

import pbi
from conftest import ROOT, cli

STOCKTON = ROOT / "docs/examples/lateral/stockton.toml"
STOCKTON_TMDS = ROOT / "docs/examples/lateral/stockton-tmds.toml"


def test_the_coefficients_are_the_clis():
    frame = pbi.lateral_coefficients([0.5, 0.9, 1.2], pedestrian="hof2007", pace_frequency_hz=1.7)
    report = json.loads(
        cli(
            "lateral", "coefficients", "--frequencies", "0.5:1.2:3", "--pedestrian", "hof2007",
            "--pace", "1.7", "--json",
        ).stdout
    )
    rows = report["rows"]
    assert list(frame.columns) == ["frequency_hz", "damping_n_s_per_m", "added_mass_kg"]
    # 0.5:1.2:3 is 0.5, 0.85, 1.2: compare the shared frequencies to the last bit.
    for i, j in [(0, 0), (2, 2)]:
        for key in frame.columns:
            assert frame[key][i] == rows[j][key]
    assert frame.attrs["pedestrian"] == report["pedestrian"]
    assert frame.attrs["lateral_frequency_hz"] == 0.85
    # Macdonald 2009 §5b: "k is just over 200 N s/m, at a frequency of 1.2 Hz".
    table1 = pbi.lateral_coefficients([1.2], pedestrian={"preset": "macdonald2009"})
    assert -215 < table1["damping_n_s_per_m"][0] < -200


def test_stability_is_the_clis_and_dynsyss():
    ours = pbi.lateral_stability(scenario=STOCKTON_TMDS, curve="dynsys")
    theirs = json.loads(
        cli("lateral", "stability", "--scenario", str(STOCKTON_TMDS), "--curve", "dynsys", "--json").stdout
    )
    assert ours == theirs
    # DynSys's LatSync_McRobie on the same inputs: 1956.2 (fixtures/lateral/stockton/README.md).
    assert abs(ours["critical_walkers"] - 1956.2) < 0.002 * 1956.2
    bare = pbi.lateral_stability(STOCKTON, curve="arup")
    assert abs(bare["critical_walkers"] - 333.4) < 0.5


def test_the_time_domain_onset_is_the_clis():
    ours = pbi.lateral_stability(STOCKTON, time_domain=True)
    theirs = json.loads(
        cli("lateral", "stability", str(STOCKTON), "--time-domain", "--json").stdout
    )
    assert ours == theirs
    onset = ours["time_domain"]
    # The time domain against the eigenvalues, two computations of the same physics.
    assert abs(onset["critical_walkers"] / ours["critical_walkers"] - 1) < 0.02
    assert [t["growth_rate_per_s"] < 0 for t in onset["trials"][:2]] == [True, False]
    assert pbi.lateral_stability(STOCKTON, time_domain=False)["time_domain"] is None


def test_a_lateral_check_with_models_is_the_clis():
    ramp = ROOT / "docs/examples/lateral/ramp.toml"
    ours = pbi.check(ramp, models=True, guideline="hivoss", width_m=4, traffic_class="TC1")
    theirs = json.loads(
        cli(
            "check", str(ramp), "--guideline", "hivoss", "--width-m", "4", "--traffic-class",
            "TC1", "--models", "--json",
        ).stdout
    )
    assert ours == theirs
    [crowd] = ours["lateral"]["crowds"]
    assert (crowd["walkers"], crowd["stream"]) == (15, 30)


def test_a_lateral_run_is_the_clis():
    run = pbi.simulate(STOCKTON_TMDS, models="lateral")
    printed = json.loads(cli("run", str(STOCKTON_TMDS), "--model", "lateral", "--json").stdout)
    assert run.summary()["models"] == printed["models"]
    assert printed["quantity"] == "lateral deck acceleration"


@pytest.mark.parametrize(
    "call, key",
    [
        (lambda: pbi.lateral_coefficients(pace_frequency_hz=-1.0), "pace_frequency_hz"),
        (lambda: pbi.lateral_coefficients([0.9, -1.0]), "frequencies_hz[1]"),
        (lambda: pbi.lateral_coefficients(pedestrian={"mass_kg": -70.0}), "pedestrian.mass_kg"),
        (lambda: pbi.lateral_coefficients(pedestrian="SA"), "pedestrian.preset"),
        (lambda: pbi.lateral_coefficients(pedestrian={"mass": 70.0}), "pedestrian.mass"),
        (lambda: pbi.lateral_coefficients(cycles=0), "cycles"),
        (lambda: pbi.lateral_stability(STOCKTON, curve="bogus"), "curve"),
        (lambda: pbi.lateral_stability(STOCKTON, max_walkers=0.0), "max_walkers"),
        (lambda: pbi.lateral_stability(scenario=None), "scenario"),
        (lambda: pbi.lateral_stability(STOCKTON, time_domain={"clusters": 0}),
         "time_domain.clusters"),
        (lambda: pbi.lateral_stability(STOCKTON, time_domain={"duration_s": 30.0}),
         "time_domain.duration_s"),
        (lambda: pbi.lateral_stability(STOCKTON, time_domain={"trial": 30.0}), "time_domain.trial"),
    ],
)
def test_bad_input_is_refused_with_its_key(call, key):
    with pytest.raises(pbi.InputError) as e:
        call()
    assert e.value.key == key, str(e.value)


def test_a_vertical_model_on_lateral_modes_is_refused_by_key():
    with pytest.raises(pbi.PbiError) as e:
        pbi.simulate(STOCKTON_TMDS, models="pbi")
    assert "lateral" in str(e.value)
    with pytest.raises(pbi.InputError) as e:
        pbi.simulate(STOCKTON_TMDS, models=["pbi", "lateral"])
    assert e.value.key == "models"


def test_a_lateral_monte_carlo_is_the_same_on_any_number_of_threads(tmp_path):
    # The lateral model goes through the Monte Carlo's jobs like the others: the same files,
    # byte for byte, on one thread and on two, and the lateral class of its 95th percentile.
    ramp = ROOT / "docs/examples/lateral/ramp.toml"
    frames = [
        pbi.monte_carlo(ramp, realisations=2, seed=5, models="lateral", threads=t, out=tmp_path / str(t))
        for t in (1, 2)
    ]
    assert frames[0].equals(frames[1])
    one, two = ({p.name: p.read_bytes() for p in (tmp_path / str(t)).iterdir()} for t in (1, 2))
    assert one == two
    report = frames[0].attrs["report"]["models"][0]
    assert report["model"] == "lateral"
