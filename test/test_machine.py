"""What the machine allows a realtime loop (run/machine.py): the rule that makes the one line."""

from ftc_ros.run.machine import MachineCeiling, machine_availability, measure_ceiling


def test_the_verdict_follows_the_stated_rule():
    ok = MachineCeiling(1e-3, 0.005, 1.2, 0.2, 0.9)
    assert ok.verdict() == "feasible" and ok.on_time_ceiling == 0.995
    assert MachineCeiling(1e-3, 0.03, 3.0, 0.2, 0.9).verdict() == "marginal"        # more than 1 % lost
    assert MachineCeiling(1e-3, 0.005, 1.2, 0.4, 0.9).verdict() == "marginal"       # two hops > Ts / 4
    assert MachineCeiling(1e-3, 0.005, 1.2, 0.2, 1.5).verdict() == "marginal"       # p99 beyond the period
    assert MachineCeiling(1e-3, 0.08, 9.0, 0.2, 0.9).verdict() == "not feasible"    # 8 % of periods lost
    assert MachineCeiling(1e-3, 0.005, 1.2, 0.6, 0.9).verdict() == "not feasible"   # the median trip > Ts / 2
    assert MachineCeiling(1e-2, 0.005, 1.2, 0.6, 0.9).verdict() == "feasible"       # fine at 10 ms
    line = MachineCeiling(1e-3, 0.08, 9.0, 0.2, 0.9).line()
    assert line.startswith("a 1 ms realtime period is not feasible on this machine: a busy thread loses 8.0% of")
    assert "p50 0.200 ms, p99 0.900 ms" in line and "at best 92.0% of periods on time" in line
    assert "round trip not measured" in MachineCeiling(1e-3, 0.0, 0.0, None, None).line()
    assert "why not" not in MachineCeiling(1e-3, 0.005, 1.2, 0.2, 0.9).line()   # feasible: nothing to explain
    assert line.endswith("(why not feasible: a busy thread loses 8.0% of periods (feasible: at most 1%, "
                         "marginal: 5%))")
    slow = MachineCeiling(1e-3, 0.0, 0.6, 0.566, 1.2).line()   # every period stepped, the trip too long
    assert "at best 100.0% of periods on time (why not feasible: the round trip's median 0.566 ms is more than a " \
           "quarter of the period (marginal up to half: 0.5 ms); its p99 1.200 ms is more than the period)" in slow


def test_the_measurement_returns_figures_in_range():
    avail = machine_availability(0.05)
    assert 0.0 <= avail["late_fraction"] <= 1.0 and avail["max_gap_ms"] >= 0.0
    ceiling = measure_ceiling(1e-3, lambda: (0.05, 0.2), seconds=0.05)
    assert ceiling.round_trip_p50_ms == 0.1 and ceiling.round_trip_p99_ms == 0.4   # two hops
    assert ceiling.as_dict()["verdict"] == ceiling.verdict()
