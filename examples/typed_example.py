"""A typed use of amcd: mypy checks it against the stubs shipped with the module (the test
python/tests/test_types.py). Runs too: python3 examples/typed_example.py."""

from typing import Any

import numpy as np

import amcd


def peak_gap_in(kaa: float) -> float:
    """The largest peak-to-peak gap GPPP (in) of a short spin-up at position gain kaa (A/ft)."""
    case = amcd.Case(kaa=kaa, rpm_final=200.0)
    result: amcd.SimulationResult = amcd.simulate(case)
    gppp: np.ndarray = result.intervals["GPPP"]
    return float(gppp.max())


def first_unstable(case: amcd.Case) -> Any:
    cam: dict[str, Any] = amcd.campbell(case, rpm_min=0.0, rpm_max=200.0, rpm_step=100.0)
    table: amcd.Table = cam["table"]
    assert len(table["rpm"]) > 0
    return cam["first_unstable_rpm"]


def main() -> None:
    cases: list[amcd.Case] = [amcd.Case(kaa=k, rpm_final=200.0) for k in (5000.0, 6000.0)]
    results: list[amcd.SimulationResult] = amcd.simulate_batch(cases, threads=1)
    statuses: list[str] = [r.status for r in results]
    lin = amcd.linearize(cases[0], rpm=100.0, points=20)
    loops: dict[str, amcd.Table] = lin["responses"]["sampled"]
    print(peak_gap_in(5965.0), statuses, first_unstable(cases[0]), sorted(loops))


if __name__ == "__main__":
    main()
