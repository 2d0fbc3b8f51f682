"""The plant's run (core, no ROS): phases, the lockstep gate, stamp and source rules, realtime
periods, the safety brake and the summary."""

import numpy as np
import pytest

from ftc_ros.run.plant_run import Phase, SafeRange, plant_run
from ftc_ros.run.scenario import Scenario
from ftc_ros.run.simulator import simulate
from ftc_ros.wire.messages import Command, CommandError, command_from

PERIOD = 1_000_000


class FakeClock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def make_run(mode="lockstep", duration=0.0, **kw):
    sc = Scenario.paper("ftsmc", duration=1.0)
    clock = FakeClock()
    events = []
    run = plant_run(sc.make_plant(), mode, duration, safe=sc.safe_range(), clock=clock,
                    on_event=lambda level, text: events.append((level, text)), **kw)
    return run, clock, events


def cmd(stamp, tau=(0.0, 1.0, 2.0), source="a"):
    return Command(stamp, np.array(tau, float), source)


def test_lockstep_steps_only_on_the_current_stamp_and_counts_the_rest():
    run, clock, _ = make_run()
    assert run.phase is Phase.WAITING and run.holding
    assert run.offer(cmd(0))
    assert run.phase is Phase.RUNNING and run.plant.k == 1
    assert not run.offer(cmd(0))              # the state already answered: duplicate
    assert not run.offer(cmd(5 * PERIOD))     # ahead of the state: future
    assert run.offer(cmd(PERIOD)) and run.offer(cmd(2 * PERIOD))
    assert not run.offer(cmd(PERIOD))         # an old one: stale
    assert (run.counts["duplicate"], run.counts["future"], run.counts["stale"]) == (1, 1, 1)
    assert run.plant.k == 3


def test_the_run_follows_one_source_and_a_silent_one_is_replaced():
    run, clock, events = make_run(source_timeout=0.2)
    assert run.offer(cmd(0, source="first"))
    assert not run.offer(cmd(PERIOD, source="second"))      # foreign while "first" answers
    assert run.counts["foreign"] == 1 and run.plant.k == 1
    assert any("second publisher" in text for _, text in events)
    clock.t += 0.1
    assert run.offer(cmd(PERIOD, source="first"))
    clock.t += 0.5                                           # "first" silent for longer than the timeout
    assert run.offer(cmd(2 * PERIOD, source="second"))
    assert run.source == "second" and run.summary()["foreign_sources"] == ["second"]


def test_two_publishers_of_commands_stop_the_arm_and_none_steers_it():
    """A stranger with the controller's own frame_id: while two publishers are matched, nothing is applied
    (lockstep: time stands still); one left, commands are taken after source_timeout."""
    run, clock, events = make_run(source_timeout=0.2)
    assert run.offer(cmd(0, source="ctl"))
    run.contest(["/controller", "/evil"])
    assert run.phase is Phase.HELD and any(lv == "error" and "/evil" in t for lv, t in events)
    assert not run.offer(cmd(PERIOD, tau=(900.0, -900.0, 900.0), source="ctl"))   # the copied frame_id
    assert not run.offer(cmd(PERIOD, source="ctl")) and run.plant.k == 1 and run.counts["contested"] == 2
    run.contest(["/controller", "/evil"])                                        # said once per episode
    assert sum("publishers of commands (" in t for _, t in events) == 1
    run.contest(["/controller"])
    assert not run.offer(cmd(PERIOD, source="ctl"))                              # not before source_timeout
    clock.t += 0.25
    assert run.offer(cmd(PERIOD, source="ctl")) and run.plant.k == 2 and run.phase is Phase.RUNNING
    assert run.summary()["contested"] == 3 and run.summary()["contested_by"] == []


def test_realtime_brakes_while_contested_and_needs_a_fresh_command_after():
    run, clock, _ = make_run("realtime", command_timeout=0.05)
    run.note_sent(0)
    run.offer(cmd(0))
    clock.t += 0.0011
    assert run.tick() == 1 and run.phase is Phase.RUNNING
    run.contest(["/a", "/b"])
    clock.t += 0.001
    run.tick()
    assert run.phase is Phase.HELD and np.all(run.plant.qd == 0.0) and np.all(run.delivered() == 0.0)
    run.contest(["/a"])
    clock.t += 0.001
    run.tick()
    assert run.phase is Phase.HELD            # no fresh command yet: the brake stays on
    clock.t += 0.06
    run.note_sent(run.plant.time_ns)
    run.offer(cmd(run.plant.time_ns))
    clock.t += 0.001
    run.tick()
    assert run.phase is Phase.RUNNING


def test_the_safety_brake_keeps_the_arm_sane_under_an_absurd_command():
    run, clock, events = make_run()
    q0 = run.plant.q.copy()
    run.offer(cmd(0, tau=(1e7, -1e7, 1e7)))
    assert run.phase is Phase.HELD and ("sane range" in run.hold_reason or "velocity" in run.hold_reason)
    assert np.array_equal(run.plant.q, q0) and np.all(run.plant.qd == 0.0)
    assert run.counts["brake_steps"] == 1 and np.all(run.delivered() == 0.0)
    run.offer(cmd(PERIOD, tau=(0.0, 0.0, 0.0)))               # a sane command: released
    assert run.phase is Phase.RUNNING and run.hold_reason == ""
    assert any("brake released" in text for _, text in events)


def test_one_brake_for_a_batch_rows_and_a_single_run():
    """safety_brake on two rows of a PlantBatch: the row whose period left the range is put back (velocity
    zero), counted and held with the run's own reason; the sane row is untouched and runs."""
    from ftc_ros.arm.plant import OnePlant, PlantBatch
    from ftc_ros.run.plant_run import LockstepRun, safety_brake
    sc = Scenario.paper("ftsmc", duration=1.0)
    plants = [sc.make_plant(), sc.make_plant()]
    runs = [LockstepRun(p, safe=sc.safe_range()) for p in plants]
    rows = PlantBatch(plants)
    q_before = rows.q.copy()
    sent = np.array([[0.0, 1.0, 2.0], [1e7, -1e7, 1e7]])
    rows.advance(sent)
    sane_row = rows.q[0].copy()
    braked = safety_brake(rows, runs, q_before, sent, SafeRange.stack([r.safe for r in runs]))
    assert braked.tolist() == [False, True]
    assert np.array_equal(rows.q[1], q_before[1]) and np.all(rows.qd[1] == 0.0)
    assert np.array_equal(rows.q[0], sane_row) and np.any(rows.qd[0] != 0.0)
    assert [r.phase for r in runs] == [Phase.RUNNING, Phase.HELD] and runs[1].counts["brake_steps"] == 1
    assert runs[1].plant.k == 1 and "under command [10000000.0, -10000000.0" in runs[1].hold_reason
    one = OnePlant(plants[0])          # the same rule on one plant, as the nodes' runs step it
    q1 = one.q.copy()
    plants[0].advance(np.array([1e7, 1e7, 1e7]))
    assert safety_brake(one, runs[:1], q1, np.full((1, 3), 1e7)).tolist() == [True]
    assert np.array_equal(plants[0].q, q1[0]) and runs[0].phase is Phase.HELD


def test_the_drivers_are_chosen_by_mode_and_a_wrong_mode_is_refused():
    from ftc_ros.run.plant_run import LockstepRun, RealtimeRun
    assert type(make_run("lockstep")[0]) is LockstepRun and type(make_run("realtime")[0]) is RealtimeRun
    assert make_run("realtime")[0].summary()["mode"] == "realtime" and "policy" not in make_run()[0].summary()
    with pytest.raises(ValueError, match="mode must be one of lockstep, realtime"):
        make_run("sometimes")
    with pytest.raises(ValueError, match="realtime policy"):
        make_run("realtime", policy="hurry")


def test_safe_range_catches_nan_and_infinity_and_names_the_joint():
    safe = SafeRange.from_limits([-3.14] * 3, [3.14] * 3, [10.0] * 3)
    assert safe.violation(np.zeros(3), np.zeros(3)) is None
    assert "non-finite" in safe.violation(np.array([0, np.nan, 0]), np.zeros(3))
    assert "joint 2 position" in safe.violation(np.array([0, 7.0, 0]), np.zeros(3))
    assert "joint 3 velocity" in safe.violation(np.zeros(3), np.array([0, 0, 101.0]))
    assert safe.violation(np.zeros(3), np.array([0, 0, -np.inf])) is not None


def test_realtime_applies_only_answers_to_states_it_sent():
    run, clock, _ = make_run("realtime", command_timeout=0.05, policy="catch_up")
    run.note_sent(0)
    run.offer(cmd(10**18))                                    # a stamp never sent: not applied
    run.offer(cmd(0, tau=(0.0, 5.0, 0.0)))
    assert run.phase is Phase.RUNNING and run.tau[1] == 5.0
    run.offer(cmd(0, tau=(0.0, 9.0, 0.0)))                    # the same state again: duplicate
    assert run.tau[1] == 5.0
    assert (run.counts["future"], run.counts["duplicate"]) == (1, 1)
    clock.t += 0.0035                                         # three periods due
    assert run.tick() == 3 and run.counts["deadline_misses"] == 2
    clock.t += 0.1                                            # no command for 100 ms: brake
    run.tick()
    assert run.phase is Phase.HELD and "no command" in run.hold_reason and np.all(run.plant.qd == 0.0)


def test_done_after_duration_and_summary_is_data():
    run, clock, _ = make_run(duration=0.003)
    for k in range(3):
        run.offer(cmd(k * PERIOD))
    assert run.done and not run.offer(cmd(3 * PERIOD))
    s = run.summary()
    assert s["state"] == "done" and s["steps"] == 3 and s["time"] == pytest.approx(0.003)
    for key in ("refused", "stale", "future", "duplicate", "foreign", "brake_steps", "deadline_misses"):
        assert isinstance(s[key], int)


def test_command_from_checks_names_lengths_and_finiteness():
    names = ["joint1", "joint2", "joint3"]
    good = command_from(7, ["joint3", "joint1", "joint2"], [3.0, 1.0, 2.0], names, "src")
    assert good.tau.tolist() == [1.0, 2.0, 3.0] and good.source == "src"
    for bad in [(names[:2], [1.0, 2.0]), (names, [1.0, np.nan, 2.0]), (["a", "b", "c"], [1.0, 2.0, 3.0]),
                (names, [1.0, 2.0])]:
        with pytest.raises(CommandError):
            command_from(0, *bad, names)


def test_simulate_brakes_a_diverging_law_instead_of_returning_nan():
    sc = Scenario.paper("ftsmc", duration=0.2, **{"ftsmc.k1": [1e9, 1e9, 1e9]})
    res = simulate(sc)
    assert np.all(np.isfinite(res.q)) and np.all(np.abs(res.q) < 7.0)
    s = res.summary()
    assert s["brake_steps"] > 0 and s["diverged"] is True


def test_realtime_slip_steps_one_period_after_a_stall_of_its_own():
    run, clock, _ = make_run("realtime", command_timeout=0.05)   # policy "slip", the default
    run.note_sent(0)
    run.offer(cmd(0, tau=(0.0, 5.0, 0.0)))
    clock.t += 0.0405                                         # the plant was not scheduled for 40 ms
    assert run.tick() == 1 and run.plant.k == 1               # one period, not forty open-loop ones
    assert run.counts["deadline_misses"] == 39 and run.phase is Phase.RUNNING   # no brake: the stall was ours
    clock.t += 0.0004
    assert run.tick() == 0                                    # the schedule moved with it
    clock.t += 0.0007
    assert run.tick() == 1
    s = run.summary()
    assert s["slipped_periods"] == 39 and s["real_time_factor"] == pytest.approx(2 / 41)


def test_a_stall_of_the_plant_does_not_revive_a_dead_controllers_command():
    run, clock, _ = make_run("realtime", command_timeout=0.05)
    run.note_sent(0)
    run.offer(cmd(0, tau=(0.0, 50.0, 0.0)))
    clock.t += 0.0805                   # the controller died at once; 80 ms of periods, stepped as they fall due
    for _ in range(80):
        clock.t += 0.001
        run.tick()
    assert run.phase is Phase.HELD
    clock.t += 0.040                    # now the plant itself stalls for 40 ms
    run.tick()
    assert run.phase is Phase.HELD and np.all(run.plant.qd == 0.0)   # still braked, not driven by the old command


def test_the_run_report_carries_the_contracts_keys_and_says_a_contested_topic_first():
    """``plant: run`` from the run's summary: the keys tools read (interfaces.md), OK while running alone,
    WARN with two publishers, ERROR while contested; ``plant: actuator fault`` names the joint and the onset."""
    from ftc_ros.run.plant_report import fault_report, run_report
    run, _, _ = make_run()
    assert run.offer(cmd(0, source="ctl"))
    report = run_report({**run.summary(), "published_states": 2}, "/joint_commands", ["/controller"], run.holding)
    values = dict(report.values)
    assert {"mode", "brake", "time", "steps", "refused_commands"} <= set(values) and values["steps"] == "1"
    assert (report.level, values["brake"]) == ("OK", "false")
    two = run_report({**run.summary(), "published_states": 2}, "/joint_commands", ["/a", "/b"], run.holding)
    assert two.level == "WARN" and "2 publishers of /joint_commands" in two.message
    run.contest(["/controller", "/evil"])
    held = run_report({**run.summary(), "published_states": 2}, "/joint_commands", ["/controller", "/evil"],
                      run.holding)
    assert held.level == "ERROR" and "/evil" in held.message and dict(held.values)["brake"] == "true"
    sc = Scenario.paper("ftsmc", duration=1.0)
    fault = fault_report(sc.make_plant().faults.status(0.0), sc.model.joint_names, True)
    assert fault.level == "OK" and "armed on joint2" in fault.message and ("uncertainty", "on") in fault.values


class FakePort:
    """The node around a loop, as a test sees it: a graph of counts, and a log of what was asked for."""

    def __init__(self, subscribers=1, publishers=None):
        self.subscribers, self.publishers = subscribers, publishers or {}
        self.sent, self.events, self.finished = [], [], 0

    def subscriber_count(self):
        return self.subscribers

    def count_publishers(self, topic):
        return self.publishers.get(topic, 0)

    def note_publishers(self):
        pass

    def publish_state(self, with_clock=False):
        self.sent.append(with_clock)

    def finish(self):
        self.finished += 1

    def on_run_event(self, level, text):
        self.events.append((level, text))


def make_lockstep_loop(port, lead=2, duration=0.0):
    from ftc_ros.run.plant_loop import LockstepLoop
    from ftc_ros.run.plant_run import LockstepGate
    run, clock, _ = make_run(duration=duration)
    gate = LockstepGate(True, lead, 0.0, 0.001)
    return LockstepLoop(run, gate, port, 1, "/joint_commands", wall=clock), run, clock


def test_the_lockstep_loop_starts_with_its_subscribers_and_calls_a_long_silence_a_stall():
    """No state before /joint_states has its subscribers; an unanswered state is re-sent with /clock each tick;
    the fifth silent tick holds the arm, and the reason names what is missing from the graph."""
    from ftc_ros.run.plant_watch import STALL_TICKS
    port = FakePort(subscribers=0, publishers={"/joint_commands": 1})
    loop, run, _ = make_lockstep_loop(port)
    loop.tick()
    assert port.sent == [] and not loop.started
    port.subscribers = 1
    loop.tick()
    assert port.sent == [False] and loop.started
    loop.command(cmd(0, source="ctl"))
    assert run.plant.k == 1 and port.sent == [False, False]   # the step's state
    for _ in range(STALL_TICKS):
        loop.tick()                      # the first tick sees k move: not silent yet
    assert run.phase is Phase.RUNNING and port.sent[2:] == [True] * (STALL_TICKS - 1)
    loop.tick()
    assert run.phase is Phase.HELD and "/reference has no publisher" in run.hold_reason


def test_the_lockstep_loop_defers_a_state_the_recorder_has_not_caught_up_with():
    """With a recorder waited for and a lead of 2, state 2 waits for the acknowledgement of state 0 and goes out
    when it comes; the last state goes out at once, and the loop is done once the recorder has it."""
    port = FakePort(publishers={"/recorder/progress": 1})
    loop, run, _ = make_lockstep_loop(port, lead=2, duration=0.004)
    loop.start()
    for k in range(2):
        loop.command(cmd(k * PERIOD, source="ctl"))
    assert run.plant.k == 2 and loop.deferred and len(port.sent) == 2   # states 0 and 1 out; 2 held
    assert loop.poll() > 0 and loop.deferred   # waits for the acknowledgement, not a busy loop
    loop.acknowledged(0)
    assert not loop.deferred and len(port.sent) == 3
    loop.command(cmd(2 * PERIOD, source="ctl"))
    loop.acknowledged(1 * PERIOD)
    loop.command(cmd(3 * PERIOD, source="ctl"))
    assert run.done and len(port.sent) == 5 and port.finished == 1   # the end is not held back
    assert not loop.done()                                           # but the recorder must have it
    loop.acknowledged(4 * PERIOD)
    assert loop.done()


def test_the_plants_watches_say_each_kind_once_per_two_seconds_and_a_late_second_once():
    """Throttle: a kind of message (without its ``t=`` prefix) once per 2 s; LateShare: a second with more than
    5 % of its periods late is said, one within it is not; StatusPacer: due on a changed key, every 100th
    sample, and soon after an event but not twice within 0.1 s."""
    from ftc_ros.run.plant_watch import LateShare, StatusPacer, Throttle
    throttle = Throttle()
    assert throttle.allows("t=1 s: brake: no command", 0.0)
    assert not throttle.allows("t=2 s: brake: no command", 1.9) and throttle.allows("t=2 s: other", 1.9)
    assert throttle.allows("t=3 s: brake: no command", 2.0)
    late = LateShare(0.001)
    assert late.warning(50, 1000) is None                       # 5 %: not more than the share
    assert "40% of the last second's periods" in late.warning(450, 2000) and "1000 Hz" in late.warning(451, 2000 + 1)
    pacer = StatusPacer(100)
    assert pacer.at_step(1, ("a",)) and not pacer.at_step(2, ("a",)) and pacer.at_step(100, ("a",))
    assert pacer.at_step(101, ("b",))                           # a change of the fault or the run
    pacer.sent(10.0)
    assert not pacer.at_event(10.05) and pacer.at_step(102, ("b",))   # owed: goes out with the next state
    pacer.sent(10.06)
    assert pacer.at_event(10.2) and pacer.at_second(10.2)
