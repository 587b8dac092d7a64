"""Round trips: to_dict, repr, == and pickling of cases (controller blocks included) and results,
and a process pool of amcd.simulate against amcd.simulate_batch."""

import concurrent.futures
import multiprocessing
import os
import pickle

import numpy as np
import pytest

import amcd

SYNCHRONOUS = os.path.join(os.path.dirname(__file__), "..", "..", "experiments", "controllers", "synchronous.toml")
# A short run of the synchronous case: 0 -> 300 rpm, printed every 5 s.
SHORT = dict(rpm_final=300.0, print_interval=5.0)


def synchronous_case(**keys):
    case = amcd.Case(config=SYNCHRONOUS)
    case.update(**keys)
    return case


def test_to_dict_carries_the_controller_blocks():
    case = synchronous_case(**SHORT)
    d = case.to_dict()
    assert "[[controller.axial.block]]" in d["controller"] and 'type = "synchronous"' in d["controller"]
    again = amcd.Case(**d)
    assert again == case
    assert again.controller_parameters == case.controller_parameters
    assert again.get("axial.synchronous.gain") == case.get("axial.synchronous.gain") == 3000.0
    # The blocks act: the same run as the case's, and not the listing PD's.
    run, rerun = amcd.simulate(case), amcd.simulate(again)
    assert rerun == run
    plain = amcd.Case(**{k: v for k, v in d.items() if k != "controller"})
    assert plain != case and plain.controller is None
    assert not np.array_equal(amcd.simulate(plain).intervals["GPPP"], run.intervals["GPPP"])


def test_repr_shows_the_controller_and_reads_back():
    case = synchronous_case(kar=25.0)
    text = repr(case)
    assert text.startswith("amcd.Case(") and "kar=25" in text and "controller=" in text and "synchronous" in text
    assert eval(text, {"amcd": amcd}) == case
    assert "controller" not in repr(amcd.Case(kar=25.0))


def test_station_loops_that_differ_round_trip():
    case = amcd.Case(rpm_final=500.0)
    case.controller = """
[controller.axial]
[[controller.axial.block]]
type = "pd"
kp = 6000.0
[[controller.axial.block]]
type = "notch"
harmonic = 2
width = 4.0
[controller.axial.B]
notch = { depth = 20.0 }
[controller.radial]
[[controller.radial.block]]
type = "pid"
ki = 50.0
anti_windup = "back_calculation"
[[controller.radial.block]]
type = "low_pass"
order = 1
frequency = 150.0
"""
    text = case.controller
    assert "[controller.axial.A]" in text and "[controller.axial.B]" in text and "depth = 20" in text
    again = amcd.Case(**case.to_dict())
    assert again == case and again.controller == text
    assert again.get("axial.B.notch.depth") == 20.0 and again.get("axial.A.notch.depth") == 40.0
    assert amcd.simulate(again) == amcd.simulate(case)


def test_equality_sees_every_key_and_block():
    a, b = synchronous_case(), synchronous_case()
    assert a == b and not (a != b)
    b.kaa = 6000.0
    assert a != b
    b = synchronous_case()
    b.set("axial.synchronous.phase", 100.0)
    assert a != b
    assert a != "a case" and (a == 1) is False
    with pytest.raises(TypeError):
        hash(a)  # mutable: no hash


def test_controller_key_errors_name_it():
    with pytest.raises(ValueError, match="controller"):
        amcd.Case(controller=5)
    with pytest.raises(ValueError, match="controller"):
        amcd.Case(controller="[controller.sideways]\n")
    case = synchronous_case()
    case.controller = None
    assert case.controller is None and case == amcd.Case()


def test_cases_pickle_exactly():
    case = synchronous_case(axial_warp=0.0041, **SHORT)
    for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
        again = pickle.loads(pickle.dumps(case, protocol=protocol))
        assert again == case and again is not case
    assert pickle.loads(pickle.dumps(amcd.Case())) == amcd.Case()
    with pytest.raises(ValueError, match="state"):
        amcd.Case.__new__(amcd.Case).__setstate__((99, b"", b"", b"", None))


def test_results_pickle_exactly():
    result = amcd.simulate(synchronous_case(**SHORT), history_every=500)
    again = pickle.loads(pickle.dumps(result))
    assert again == result
    assert again.status == result.status and again.samples == result.samples
    for table in ("intervals", "history"):
        for name, column in getattr(result, table).items():
            assert getattr(again, table)[name].dtype == column.dtype
            assert getattr(again, table)[name].tobytes() == column.tobytes()
    # A run that stops early keeps its touchdown.
    touchdown = amcd.simulate(amcd.Case(kaa=2000.0, rpm_final=100.0))
    assert touchdown.status != "completed" and pickle.loads(pickle.dumps(touchdown)) == touchdown
    assert touchdown != result


def test_analyses_pickle():
    cam = amcd.campbell(amcd.Case(), rpm_min=0, rpm_max=200, rpm_step=100)
    again = pickle.loads(pickle.dumps(cam))
    assert type(again["table"]) is amcd.Table
    for name, column in cam["table"].items():
        assert np.array_equal(again["table"][name], column, equal_nan=column.dtype.kind == "f")
    lin = amcd.linearize(amcd.Case(), rpm=100, points=20)
    loop = pickle.loads(pickle.dumps(lin))["responses"]["sampled"]["axial A"]
    assert np.array_equal(loop["L"], lin["responses"]["sampled"]["axial A"]["L"])


def test_a_process_pool_equals_simulate_batch():
    cases = [amcd.Case(kaa=k, kar=40.0, rpm_final=200.0) for k in (5000.0, 6000.0, 7000.0)]
    cases.append(synchronous_case(rpm_final=200.0))
    spawn = multiprocessing.get_context("spawn")  # the children import amcd afresh
    with concurrent.futures.ProcessPoolExecutor(max_workers=2, mp_context=spawn) as pool:
        pooled = list(pool.map(amcd.simulate, cases))
    assert pooled == amcd.simulate_batch(cases)
    assert len({r.intervals["GPPP"].tobytes() for r in pooled}) == len(cases)
