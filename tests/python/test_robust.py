"""Robustness (issue 15): option values copied as (name, value) pairs, list values of numbers only, time controls,
and a corpus of bad input, each an exception naming the option, none a crash of the interpreter.

    PYTHONPATH=BUILD/python /usr/bin/python3 -m pytest -q tests/python/test_robust.py
"""
import pytest

import spam
from conftest import PERIODIC36, run_python


def test_global_value_with_blanks_stays_one_value(tmp_path):
    # the global database seeds each simulation's: a value with blanks must not become options of its own
    proc = run_python(tmp_path, f"""
        import spam
        spam.initialize(["-spam_summary", "s -spam_perturb 0.5"])
        with spam.Simulation({str(PERIODIC36)!r}) as sim:
            assert sim.option("spam_summary") == "s -spam_perturb 0.5", sim.option("spam_summary")
            assert sim.option("spam_perturb") is None, sim.option("spam_perturb")
        print("done")
        """)
    assert proc.stdout.strip().endswith("done")


@pytest.mark.parametrize("value", [[6, "6"], ["6,6"], (6, None), [6, [6]], ["a b", 1]])
def test_list_values_take_numbers_only(periodic36, value):
    with pytest.raises(ValueError, match="numbers or bools"):
        spam.Simulation(periodic36, lattice_n=value)


def test_list_values_of_numbers(periodic36):
    import numpy as np
    with spam.Simulation(periodic36, lattice_n=np.array([6, 6]), gravity=[0.0, np.float64(-0.5)]) as sim:
        assert sim.option("spam_lattice_n") == "6,6"


def test_zero_step_is_an_error_not_a_hang(periodic36):
    with spam.Simulation(periodic36, ts_dt=0) as sim:
        with pytest.raises(spam.Error, match="-ts_dt must be positive"):
            sim.run(1.0)


# The corpus through Python: (keywords, text of the error). Each raises spam.Error (or ValueError/TypeError from
# the bindings); they run in one fresh interpreter, so that a crash would show as its exit status, not take pytest.
CORPUS = [
    (dict(spam_scene="nosuch"), "Unknown scene -spam_scene nosuch"),
    (dict(kernel="foo"), "-spam_kernel foo"),
    (dict(eos="foo"), "-spam_eos foo"),
    (dict(model="md", potential="foo"), "-spam_potential foo"),
    (dict(ts_type="foo"), "-ts_type"),
    (dict(twin="foo"), "-spam_twin"),
    (dict(rule_rates="fluid:fluid=foo"), "-spam_rule_rates"),
    (dict(h=0), "-spam_h"),
    (dict(h=float("nan")), "-spam_h"),
    (dict(h=float("inf")), "-spam_h"),
    (dict(h=1e-300), "-spam_h"),
    (dict(ts_dt=0), "-ts_dt"),
    (dict(ts_dt=float("nan")), "-ts_dt"),
    (dict(ts_max_steps=-1), "-ts_max_steps"),
    (dict(ts_max_time=-1.0), "-ts_max_time"),
    (dict(mass=-1), "-spam_mass"),
    (dict(e0=-1), "-spam_e0"),
    (dict(kinetic_energy=float("inf")), "-spam_kinetic_energy"),
    (dict(gravity=[0.0, float("nan")]), "-spam_gravity"),
    (dict(lattice_n=[65536, 65537]), "-spam_lattice_n"),
    (dict(lattice_n=[6, "6"]), "numbers or bools"),
    (dict(lattice_spacing=0), "-spam_lattice_spacing"),
    (dict(skin=-1), "-spam_skin"),
    (dict(summary="/nonexistent/dir/s.json"), "-spam_summary"),
    (dict(output="/nonexistent/dir/o.h5"), "-spam_output"),
    (dict(hh=2), "-spam_hh"),
    (dict(options_file="/nonexistent/scene.opts"), "/nonexistent/scene.opts"),
    (dict(seed=99999999999999999999), "-spam_seed: '99999999999999999999' does not fit an integer"),
    (dict(ensemble=200000), "-spam_ensemble takes 0 (one run)"),
    (dict(thermostat="foo"), "-spam_thermostat"),
]


def test_coincident_particles_are_a_named_error():
    # two smoothed particles at one point (the second through the periodic wrap): named at set-up, not a NaN
    import numpy as np
    x = np.array([[1.0, 1.0], [3.0, 2.0], [7.0, 1.0]])
    with pytest.raises(spam.Error, match=r"Particle 0 is at the same position \(1\., 1\.\) as particle 2"):
        spam.Simulation(options_file=str(PERIODIC36), particles=dict(x=x), box=([0, 0], [6, 6])).setup()


def test_bad_input_corpus(tmp_path):
    code = f"""
        import spam
        nan, inf = float("nan"), float("inf")
        corpus = {CORPUS!r}
        bad = []
        for kw, text in corpus:
            kw = dict(kw)
            options_file = kw.pop("options_file", {str(PERIODIC36)!r})
            try:
                with spam.Simulation(options_file, **kw) as sim:
                    sim.step(2)
            except (spam.Error, ValueError, TypeError) as err:
                if text not in str(err):
                    bad.append((kw, text, str(err).splitlines()[0]))
            else:
                bad.append((kw, text, "no error"))
        assert not bad, bad
        print("done", len(corpus))
        """
    proc = run_python(tmp_path, code, timeout=300)
    assert proc.stdout.strip().endswith(f"done {len(CORPUS)}")
    assert len(CORPUS) >= 20
