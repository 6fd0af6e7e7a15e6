"""What Python users expect of objects (issue 36, "Python habits"): pickling and deep copies of
every object, so that multiprocessing and joblib can send and return them; `to_dict()` and
`==` for the specs; notebook tables (`_repr_html_`); a `progress=` option on the long studies
that changes none of their numbers."""

import copy
import multiprocessing
import pickle
import sys
import types

import numpy as np
import pytest

import pbi
from conftest import ROOT

STREAM = ROOT / "docs/examples/crowd/stream.toml"
DAMPERS = ROOT / "docs/examples/dampers/scenario.toml"


def modal_deck(name=None):
    """A simply supported 10 m deck as a table of two modes, as another FE program writes it."""
    stations = np.linspace(0.0, 10.0, 21)
    shapes = np.column_stack([np.sin(j * np.pi * stations / 10.0) for j in (1, 2)])
    return pbi.Bridge.modal(
        frequencies_hz=[2.0, 8.0], damping_ratios=[0.01], shapes=shapes, stations_m=stations,
        modal_masses_kg=[5000.0, 5000.0], name=name,
    )


def copies(obj):
    """`obj` through pickle and through deepcopy."""
    return [pickle.loads(pickle.dumps(obj)), copy.deepcopy(obj)]


def same_run(a, b):
    assert a.models == b.models
    assert a.summary() == b.summary()
    for model in a.models:
        assert a[model].keys() == b[model].keys()
        for channel in a[model].keys():
            assert a[model][channel].tobytes() == b[model][channel].tobytes(), (model, channel)


def scenarios():
    deck = modal_deck()
    return {
        "default": pbi.default_scenario(),
        "file": pbi.Scenario.from_file(DAMPERS),
        "dict": pbi.Scenario.from_dict({"walk": {"pace_frequency_hz": 2.1}, "output": {"signal": "raw"}}),
        "on a modal bridge": pbi.Scenario.from_dict({"walkers": [{"preset": "SB"}]}, bridge=deck),
        "on a beam": pbi.Scenario.from_dict({}, bridge=pbi.Bridge.beam([12.0], 2.0e8, 800.0, [0.01])),
    }


@pytest.mark.parametrize("kind", list(scenarios()))
def test_a_scenario_pickles_and_copies_and_runs_the_same(kind):
    s = scenarios()[kind]
    ran = pbi.simulate(s, models="pbi,mf")
    for other in copies(s):
        assert other == s and other.name == s.name
        assert hash(other) == hash(s) and hash(other.bridge) == hash(s.bridge)
        same_run(pbi.simulate(other, models="pbi,mf"), ran)


def test_a_bridge_pickles_and_copies_every_way_it_is_made():
    bridges = [
        pbi.Bridge.paper_beam(),
        pbi.Bridge.from_file(ROOT / "docs/examples/two-span/deck.toml"),
        pbi.Bridge.beam([10.0, 12.0], 3.0e8, 900.0, [0.01]),
        modal_deck(),
        modal_deck("deck A"),
        pbi.Scenario.from_file(DAMPERS).bridge,  # with its damper and occupants
    ]
    for b in bridges:
        for other in copies(b):
            assert other == b, repr(b)
            assert repr(other) == repr(b) and other.dofs == b.dofs
            for key, values in b.modes().items():
                assert np.array_equal(other.modes()[key], values, equal_nan=True)
    assert bridges[0] != bridges[2] and bridges[3] != bridges[4]


def test_runs_and_responses_pickle_and_copy_read_only():
    run = pbi.simulate(pbi.Scenario.from_file(ROOT / "docs/examples/crowd/group.toml"))
    for other in copies(run):
        same_run(other, run)
        assert not other["pbi"]["accel_m_s2"].flags.writeable
        for w in range(len(run["pbi"].on_deck_s)):
            assert np.array_equal(other["pbi"].contact_position_m(w), run["pbi"].contact_position_m(w), equal_nan=True)
    response = run["mo"]
    for other in copies(response):
        assert other.keys() == response.keys() and other.on_deck_s == response.on_deck_s
        assert np.array_equal(other["accel_m_s2"], response["accel_m_s2"])
    # A copy's summary is the caller's to edit, as the run's own is.
    edited = run.summary()
    edited["models"][0]["peak_accel_m_s2"] = -1.0
    assert run.summary()["models"][0]["peak_accel_m_s2"] > 0


def test_specs_and_reports_pickle_and_copy():
    specs = [
        pbi.SA,
        pbi.Walker("SB", pace_frequency_hz=2.0, count=3, headway_s=1.0),
        pbi.Walker(pbi.SC, direction="backward"),
        pbi.Stream(traffic_class="TC2", deck_width_m=2.0, population={"pace_frequency_hz": {"mean": 1.9, "sd": 0.2}}),
    ]
    for spec in specs:
        assert all(other == spec for other in copies(spec))
    report = pbi.check(ROOT / "docs/examples/check/two-span.toml")
    for other in copies(report):
        assert other == report and type(other) is pbi.CheckReport
    mc = pbi.monte_carlo(STREAM, realisations=2, models="mf").attrs["report"]
    assert all(other == mc and type(other) is pbi.MonteCarloReport for other in copies(mc))


def _run_in_worker(scenario):
    return pbi.simulate(scenario, models="pbi,mf")


def test_a_spawned_process_takes_a_scenario_on_a_modal_bridge_and_returns_its_run():
    scenario = pbi.Scenario.from_dict({"walkers": [{"preset": "SA", "pace_frequency_hz": 2.0}]}, bridge=modal_deck())
    context = multiprocessing.get_context("spawn")
    with context.Pool(1) as pool:
        returned = pool.apply(_run_in_worker, (scenario,))
    same_run(returned, pbi.simulate(scenario, models="pbi,mf"))


@pytest.mark.parametrize("kind", list(scenarios()))
def test_a_scenario_is_its_dict(kind):
    s = scenarios()[kind]
    table = s.to_dict()
    bridge = {"on a modal bridge": modal_deck(), "on a beam": pbi.Bridge.beam([12.0], 2.0e8, 800.0, [0.01])}.get(kind)
    again = pbi.Scenario.from_dict(table, bridge=bridge)
    assert again == s and again.name == s.name
    same_run(pbi.simulate(again, models="mf"), pbi.simulate(s, models="mf"))
    table["walk"] = {"pace_frequency_hz": 1.7}
    assert s.to_dict() != table  # a new dict at each call
    assert pbi.Scenario.from_dict(table, bridge=bridge) != s


def test_a_files_dict_has_its_paths_from_the_root(tmp_path, monkeypatch):
    s = pbi.Scenario.from_file(ROOT / "docs/examples/two-span/scenario.toml")
    monkeypatch.chdir(tmp_path)  # a dict's paths are relative to the working directory
    again = pbi.Scenario.from_dict(s.to_dict())
    assert again == s and again.first_frequency_hz == s.first_frequency_hz


def test_bridges_walkers_and_streams_are_their_dicts():
    beam = pbi.Bridge.beam([10.0, 12.0], 3.0e8, 900.0, [0.01], supports=["pin", "roller", "roller"])
    assert pbi.Bridge.from_dict(beam.to_dict()) == beam
    assert pbi.Bridge.from_dict(pbi.Bridge.paper_beam().to_dict()) == pbi.Bridge.paper_beam()
    deck = modal_deck("deck A")
    again = pbi.Bridge.modal(**deck.to_dict())
    assert again == deck and again.modes()["frequency_hz"].tolist() == [2.0, 8.0]
    assert pbi.Bridge.modal(**{**deck.to_dict(), "frequencies_hz": [2.5, 8.0]}) != deck
    with pytest.raises(pbi.InputError):
        pbi.Scenario.from_file(DAMPERS).bridge.to_dict()
    for w in [pbi.Walker("SB", pace_frequency_hz=2.0, count=3), pbi.Walker(pbi.SC, direction="backward"), pbi.Walker()]:
        assert pbi.Walker.from_dict(w.to_dict()) == w
    assert pbi.Walker("SA") != pbi.Walker("SB")
    for s in [
        pbi.Stream(persons_per_s=0.5, duration_s=30.0),
        pbi.Stream(persons_per_m2=0.3, deck_width_m=2.5, forward_share=0.7),
        pbi.Stream(traffic_class="TC3", deck_width_m=2.0, population={"pace_frequency_hz": {"mean": 1.9, "sd": 0.2}}),
    ]:
        assert pbi.Stream.from_dict(s.to_dict()) == s
    with pytest.raises(pbi.InputError) as e:
        pbi.Walker.from_dict({"preset": "SA", "pace_hz": 2.0})
    assert e.value.key == "walkers.pace_hz"


def test_notebook_tables_show_the_key_figures_escaped():
    run = pbi.simulate(pbi.default_scenario())
    page = run._repr_html_()
    peak = run.summary()["models"][0]["peak_accel_m_s2"]
    assert page.startswith("<table") and f"{peak:.4g}" in page and "maximum" in page or "mean" in page
    assert "<td>pbi</td>" in page and "<td>mo</td>" in page
    assert "samples" in run["pbi"]._repr_html_()
    beam = pbi.Bridge.paper_beam()
    assert f"{beam.modes()['frequency_hz'][0]:.4g}" in beam._repr_html_()
    hostile = modal_deck("<b>deck & co</b>")
    assert "&lt;b&gt;deck &amp; co&lt;/b&gt;" in hostile._repr_html_() and "<b>" not in hostile._repr_html_()
    check = pbi.check(ROOT / "docs/examples/check/two-span.toml")
    assert check["verdict"] in check._repr_html_()
    mc = pbi.monte_carlo(STREAM, realisations=2, models="mf").attrs["report"]
    p95 = mc["models"][0]["statistics"]["peak_accel_m_s2"]["p95"]
    assert f"{p95:.4g}" in mc._repr_html_()
    assert "Scenario" in pbi.default_scenario()._repr_html_()


def test_a_modal_bridge_without_a_name_says_what_it_is():
    assert repr(modal_deck()).startswith("Bridge(modal bridge, 10.00 m")
    assert repr(modal_deck("deck A")).startswith('Bridge("deck A", 10.00 m')


class Recorder:
    def __init__(self):
        self.calls = []

    def __call__(self, done, total):
        self.calls.append((done, total))


def check_calls(calls, total):
    assert calls[0] == (0, total) and calls[-1] == (total, total), calls
    done = [d for d, _ in calls]
    assert done == sorted(set(done)) and all(t == total for _, t in calls)


def test_progress_is_reported_and_changes_no_number(tmp_path):
    kwargs = dict(ratios="0.8:1.2:5", subjects="SA,SB", repetitions=2, seed=4, models="pbi,mf", step_time_cv=0.02)
    plain = pbi.sweep(**kwargs, threads=1, out=tmp_path / "plain")
    seen = Recorder()
    watched = pbi.sweep(**kwargs, threads=2, progress=seen, out=tmp_path / "watched")
    check_calls(seen.calls, len(plain) // 2)  # a walk is a row of each of the two models
    assert watched.equals(plain)
    for name in ("sweep.csv", "summary.csv"):
        assert (tmp_path / "plain" / name).read_bytes() == (tmp_path / "watched" / name).read_bytes()
    seen = Recorder()
    part = pbi.sweep(**kwargs, shard=(1, 3), out=tmp_path / "part", progress=seen)
    assert part is not None
    check_calls(seen.calls, len(part) // 2)
    assert 0 < len(part) < len(plain)
    seen = Recorder()
    mc = pbi.monte_carlo(STREAM, realisations=3, seed=2, models="pbi,mf", threads=2, progress=seen)
    check_calls(seen.calls, 6)
    assert mc.equals(pbi.monte_carlo(STREAM, realisations=3, seed=2, models="pbi,mf", threads=1))
    seen = Recorder()
    run = pbi.simulate(models="pbi,mf,mo", progress=seen)
    assert seen.calls == [(0, 3), (1, 3), (2, 3), (3, 3)]
    same_run(run, pbi.simulate(models="pbi,mf,mo"))


def test_an_exception_in_progress_stops_the_study():
    class Enough(Exception):
        pass

    def stop(done, total):
        if done > 0:
            raise Enough

    with pytest.raises(Enough):
        pbi.sweep(ratios="0.5:1.5:2001", repetitions=3, progress=stop)  # minutes of work
    with pytest.raises(pbi.InputTypeError) as e:
        pbi.sweep(ratios="1:1:1", progress="yes")
    assert e.value.key == "progress"


def test_the_tqdm_adapter(monkeypatch):
    bars = []

    class FakeBar:
        def __init__(self, total, **options):
            self.total, self.options, self.n, self.closed = total, options, 0, False
            bars.append(self)

        def update(self, step):
            self.n += step

        def close(self):
            self.closed = True

    fake = types.ModuleType("tqdm.auto")
    fake.tqdm = FakeBar
    monkeypatch.setitem(sys.modules, "tqdm", types.ModuleType("tqdm"))
    monkeypatch.setitem(sys.modules, "tqdm.auto", fake)
    pbi.sweep(ratios="0.9:1.1:3", subjects="SA", models="mf", progress=pbi.progress.tqdm(desc="paces"))
    assert len(bars) == 1 and bars[0].total == 3 * 3 and bars[0].n == 9 and bars[0].closed  # 3 repetitions
    assert bars[0].options == {"desc": "paces"}
    monkeypatch.setitem(sys.modules, "tqdm", None)
    monkeypatch.setitem(sys.modules, "tqdm.auto", None)
    with pytest.raises(ModuleNotFoundError) as e:
        pbi.progress.tqdm()
    assert isinstance(e.value, pbi.PbiError) and "pip install tqdm" in str(e.value)
