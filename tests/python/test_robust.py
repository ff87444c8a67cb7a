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
