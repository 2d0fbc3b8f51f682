"""The nodes' parameter records, GENERATED from ftc_ros/params/schema.py by ./scripts/gen-params:
do not edit (test/test_param_docs.py fails when it is stale)."""

from __future__ import annotations

from dataclasses import dataclass

from .record import NodeRecord


@dataclass(frozen=True)
class PlantParams(NodeRecord):
    """/plant's parameters (``ftc-ros param describe plant NAME``)."""

    NODE = "plant"

    control_period: float
    """``control_period``: control period: the command is held over it [s]"""
    integration_step: float
    """``integration_step``: RK4 step [s]"""
    duration: float
    """``duration``: sim time after which the node exits with code 0; 0 = run until stopped [s]"""
    initial_positions: tuple[float, ...]
    """``initial_positions``: q(0) [rad]"""
    fault_enabled: bool
    """``fault.enabled``: the actuator fault of Eq. 2 on or off"""
    fault_joint: str | int
    """``fault.joint``: the faulty joint"""
    fault_onset: float
    """``fault.onset``: time t_f from which the fault acts (Eq. 55) [s]"""
    fault_kind: str
    """``fault.kind``: actuator: the loss of effectiveness and bias of Eq. 2 (fault.rho, fault.bias); free (not in
    the paper): the joint gets no torque at all from the onset and swings under gravity (rho = 1, f = 0;
    fault.rho and fault.bias do not apply); locked (not in the paper): a brake holds the joint at its position
    from the first control period at or after the onset, the others move on
    """
    fault_intermittent_period: float
    """``fault.intermittent.period``: intermittent fault (not in the paper): it acts in the windows onset + k
    period <= t < onset + (k + duty) period; 0: permanent (Eq. 55) [s]
    """
    fault_intermittent_duty: float
    """``fault.intermittent.duty``: intermittent fault: the share of each period it acts (> 0)"""
    fault_rho_form: str
    """``fault.rho.form``: loss of effectiveness rho(t) of Eq. 2, < 1: value(t) = offset + amplitude sin(omega (t -
    t0) + phase); offset; or offset + amplitude min(1, max(0, (t - t0) / ramp_time))
    """
    fault_rho_offset: float
    """``fault.rho.offset``: loss of effectiveness rho(t) of Eq. 2, < 1: offset of the signal"""
    fault_rho_amplitude: float
    """``fault.rho.amplitude``: loss of effectiveness rho(t) of Eq. 2, < 1: amplitude of the signal"""
    fault_rho_omega: float
    """``fault.rho.omega``: loss of effectiveness rho(t) of Eq. 2, < 1: angular frequency of the signal [rad/s]"""
    fault_rho_phase: float
    """``fault.rho.phase``: loss of effectiveness rho(t) of Eq. 2, < 1: phase of the signal [rad]"""
    fault_rho_time_origin: str
    """``fault.rho.time_origin``: loss of effectiveness rho(t) of Eq. 2, < 1: t0 of the signal: 0 (absolute) or the
    fault's onset
    """
    fault_rho_ramp_time: float
    """``fault.rho.ramp_time``: loss of effectiveness rho(t) of Eq. 2, < 1: form ramp: the time the signal takes
    from offset to offset + amplitude [s]
    """
    fault_bias_form: str
    """``fault.bias.form``: bias f(t) of Eq. 2 [Nm]: value(t) = offset + amplitude sin(omega (t - t0) + phase);
    offset; or offset + amplitude min(1, max(0, (t - t0) / ramp_time))
    """
    fault_bias_offset: float
    """``fault.bias.offset``: bias f(t) of Eq. 2 [Nm]: offset of the signal"""
    fault_bias_amplitude: float
    """``fault.bias.amplitude``: bias f(t) of Eq. 2 [Nm]: amplitude of the signal"""
    fault_bias_omega: float
    """``fault.bias.omega``: bias f(t) of Eq. 2 [Nm]: angular frequency of the signal [rad/s]"""
    fault_bias_phase: float
    """``fault.bias.phase``: bias f(t) of Eq. 2 [Nm]: phase of the signal [rad]"""
    fault_bias_time_origin: str
    """``fault.bias.time_origin``: bias f(t) of Eq. 2 [Nm]: t0 of the signal: 0 (absolute) or the fault's onset"""
    fault_bias_ramp_time: float
    """``fault.bias.ramp_time``: bias f(t) of Eq. 2 [Nm]: form ramp: the time the signal takes from offset to
    offset + amplitude [s]
    """
    fault2_enabled: bool
    """``fault2.enabled``: a second actuator fault (or lock) on another joint, at the same time as fault.* (not in
    the paper)
    """
    fault2_joint: str | int
    """``fault2.joint``: the second faulty joint"""
    fault2_onset: float
    """``fault2.onset``: time from which the second fault acts [s]"""
    fault2_kind: str
    """``fault2.kind``: as fault.kind, for the second fault"""
    fault2_intermittent_period: float
    """``fault2.intermittent.period``: as fault.intermittent.period, for the second fault [s]"""
    fault2_intermittent_duty: float
    """``fault2.intermittent.duty``: as fault.intermittent.duty, for the second fault"""
    fault2_onset_mode: str
    """``fault2.onset_mode``: as fault.onset_mode, for the second fault"""
    fault2_rho_form: str
    """``fault2.rho.form``: second fault's rho(t), < 1: value(t) = offset + amplitude sin(omega (t - t0) + phase);
    offset; or offset + amplitude min(1, max(0, (t - t0) / ramp_time))
    """
    fault2_rho_offset: float
    """``fault2.rho.offset``: second fault's rho(t), < 1: offset of the signal"""
    fault2_rho_amplitude: float
    """``fault2.rho.amplitude``: second fault's rho(t), < 1: amplitude of the signal"""
    fault2_rho_omega: float
    """``fault2.rho.omega``: second fault's rho(t), < 1: angular frequency of the signal [rad/s]"""
    fault2_rho_phase: float
    """``fault2.rho.phase``: second fault's rho(t), < 1: phase of the signal [rad]"""
    fault2_rho_time_origin: str
    """``fault2.rho.time_origin``: second fault's rho(t), < 1: t0 of the signal: 0 (absolute) or the fault's onset"""
    fault2_rho_ramp_time: float
    """``fault2.rho.ramp_time``: second fault's rho(t), < 1: form ramp: the time the signal takes from offset to
    offset + amplitude [s]
    """
    fault2_bias_form: str
    """``fault2.bias.form``: second fault's bias f(t) [Nm]: value(t) = offset + amplitude sin(omega (t - t0) +
    phase); offset; or offset + amplitude min(1, max(0, (t - t0) / ramp_time))
    """
    fault2_bias_offset: float
    """``fault2.bias.offset``: second fault's bias f(t) [Nm]: offset of the signal"""
    fault2_bias_amplitude: float
    """``fault2.bias.amplitude``: second fault's bias f(t) [Nm]: amplitude of the signal"""
    fault2_bias_omega: float
    """``fault2.bias.omega``: second fault's bias f(t) [Nm]: angular frequency of the signal [rad/s]"""
    fault2_bias_phase: float
    """``fault2.bias.phase``: second fault's bias f(t) [Nm]: phase of the signal [rad]"""
    fault2_bias_time_origin: str
    """``fault2.bias.time_origin``: second fault's bias f(t) [Nm]: t0 of the signal: 0 (absolute) or the fault's
    onset
    """
    fault2_bias_ramp_time: float
    """``fault2.bias.ramp_time``: second fault's bias f(t) [Nm]: form ramp: the time the signal takes from offset
    to offset + amplitude [s]
    """
    uncertainty_enabled: bool
    """``uncertainty.enabled``: the uncertainty Xi of Eq. 46 on or off"""
    uncertainty_coulomb: tuple[float, ...]
    """``uncertainty.coulomb``: Coulomb friction of Eq. 46: Xi_i += coulomb_i sgn(q_i) [Nm]"""
    uncertainty_viscous: tuple[float, ...]
    """``uncertainty.viscous``: viscous friction of Eq. 46: Xi_i += viscous_i q_dot_i [Nm s/rad]"""
    mode: str
    """``mode``: lockstep: one period per answered state; realtime: wall clock"""
    engine: str
    """``engine``: the forward dynamics the plant integrates (the same RK4, faults, uncertainty, saturation and
    encoders around each): pinocchio (Pinocchio's ABA, compiled; the reference), serial (the package's own ABA
    for revolute arms, compiled: about 2x cheaper, equal to Pinocchio's within round-off) or mujoco (mj_forward;
    the mujoco extra)
    """
    payload_scale: float
    """``payload_scale``: the last link's mass and rotational inertia in the plant, times the URDF's (not in the
    paper: a payload the controller's model does not know; engine pinocchio)
    """
    mjcf_file: str
    """``mjcf_file``: engine mujoco: an MJCF of the arm whose joints carry the URDF's names; empty: MuJoCo compiles
    the URDF (visual and collision geometry removed)
    """
    robot_description_file: str
    """``robot_description_file``: URDF of the arm"""
    command_timeout: float
    """``command_timeout``: realtime: brake when no command arrived for this long [s]"""
    wait_for_subscribers: int
    """``wait_for_subscribers``: start only when /joint_states has this many subscribers"""
    republish_period: float
    """``republish_period``: lockstep: wall time after which an unanswered state is re-sent and the stall reported
    [s]
    """
    clock_period: float
    """``clock_period``: sim time between /clock messages; 0 = every control period [s]"""
    thread_priority: int
    """``thread_priority``: SCHED_FIFO priority of the process in realtime runs (as ros2_control's); a lockstep run
    takes normal priority; 0 = normal scheduling
    """
    cpu_affinity: tuple[int, ...]
    """``cpu_affinity``: CPUs every thread of the process may run on (as ros2_control's cpu_affinity), set at
    start; [-1]: the operating system's choice (ftc-ros experiment --pin: the lockstep ping-pong on one CPU, the
    recorder on another)
    """
    machine_check: bool
    """``machine_check``: realtime: before the run, measure what this machine allows at the control period (a busy
    thread's lost periods, two DDS hops: 0.7 s) and say in one line whether it is feasible; the summary compares
    the loop with it
    """
    realtime_policy: str
    """``realtime_policy``: realtime, after a stall of the plant itself: slip = step one period and let sim time
    fall behind the wall clock; catch_up = integrate every missed period under the held command
    """
    summary_file: str
    """``summary_file``: write the run summary (JSON) here, every wall second and at the end; empty: none"""
    safety_position_margin: float
    """``safety.position_margin``: brake when a joint passes its URDF limit by more than this [rad]"""
    safety_velocity_factor: float
    """``safety.velocity_factor``: brake when a joint's speed exceeds this times its URDF limit"""
    wait_for_recorder: bool
    """``wait_for_recorder``: lockstep: do not run more than recorder_lead periods ahead of a recorder on the graph
    (/recorder/progress): every message of the run is in the bag
    """
    recorder_lead: int
    """``recorder_lead``: lockstep: periods the plant may run ahead of the recorder"""
    max_real_time_factor: float
    """``max_real_time_factor``: lockstep: sim time advances at most this many times wall time (like Gazebo's real-
    time factor); 0 = as fast as possible
    """
    fault_onset_mode: str
    """``fault.onset_mode``: absolute: onset = fault.onset; relative: onset = now + fault.onset, when set"""
    actuator_saturate: bool
    """``actuator.saturate``: saturate the delivered torque at actuator.effort_limits"""
    actuator_effort_limits: tuple[float, ...]
    """``actuator.effort_limits``: effort limit per joint [Nm]"""
    sensor_enabled: bool
    """``sensor.enabled``: encoder faults and noise on /joint_states as the controller sees it (the truth on
    /plant/true_joint_states)
    """
    sensor_joint: str
    """``sensor.joint``: the joints the encoder model acts on"""
    sensor_onset: float
    """``sensor.onset``: time from which bias, drift and stuck-at act (noise: always) [s]"""
    sensor_noise_sd: float
    """``sensor.noise_sd``: Gaussian noise on q [rad]"""
    sensor_velocity_noise_sd: float
    """``sensor.velocity_noise_sd``: Gaussian noise on q_dot [rad/s]"""
    sensor_bias: float
    """``sensor.bias``: constant offset of q [rad]"""
    sensor_drift: float
    """``sensor.drift``: offset of q growing from the onset [rad/s]"""
    sensor_stuck: bool
    """``sensor.stuck``: from the onset, q frozen at its value then (q_dot 0)"""
    sensor_dropout: float
    """``sensor.dropout``: a sample lost: the controller keeps the last one"""
    sensor_seed: int
    """``sensor.seed``: seed of the draws (sample k: generator (seed, k))"""
    sensor_velocity: str
    """``sensor.velocity``: measured: q_dot as the plant has it, with velocity_noise_sd; differentiated: (q_k -
    q_k-1) / control_period of the reported positions (an encoder alone)
    """
    sensor_resolution: float
    """``sensor.resolution``: encoder resolution: the positions quantised to this step (0: not quantised) [rad]"""
    command_interface: str
    """``command_interface``: joint_state: sensor_msgs/JointState on /joint_commands, effort by name, stamped with
    the state it answers (lockstep needs it); ros2_control: std_msgs/Float64MultiArray in the order of joints,
    no stamp, as effort_controllers/JointGroupEffortController takes it (realtime)
    """
    command_topic: str
    """``command_topic``: topic of the commands; empty: /joint_commands (joint_state) or
    /effort_controller/commands (ros2_control)
    """
    joints: tuple[str, ...]
    """``joints``: order of the values of a ros2_control command (the effort controller's joints parameter): the
    robot's controlled joints, each once; empty: the model's order
    """
    events: tuple[str, ...]
    """``events``: changes scheduled at sim times (--event): the node applies its own at the first control period
    whose time is >= T
    """

@dataclass(frozen=True)
class ControllerParams(NodeRecord):
    """/controller's parameters (``ftc-ros param describe controller NAME``)."""

    NODE = "controller"

    control_law: str
    """``control_law``: the active control law (changeable at run time)"""
    control_period: float
    """``control_period``: control period the law is designed for [s]"""
    robot_description_file: str
    """``robot_description_file``: URDF of the arm"""
    switch_blend_time: float
    """``switch_blend_time``: on a law switch, the torque is blended from the old to the new law over this time [s]"""
    publish_signals: bool
    """``publish_signals``: publish the law's internal signals on /controller/..."""
    signal_decimation: int
    """``signal_decimation``: publish the signals every N-th step (10: 100 Hz at 1 ms)"""
    max_effort: float
    """``max_effort``: refuse the law's own output beyond this |torque| (and any non-finite one): publish nothing,
    say so [Nm]
    """
    thread_priority: int
    """``thread_priority``: SCHED_FIFO priority of the process in realtime runs (as ros2_control's); a lockstep run
    takes normal priority; 0 = normal scheduling
    """
    cpu_affinity: tuple[int, ...]
    """``cpu_affinity``: CPUs every thread of the process may run on (as ros2_control's cpu_affinity), set at
    start; [-1]: the operating system's choice (ftc-ros experiment --pin: the lockstep ping-pong on one CPU, the
    recorder on another)
    """
    autostart: bool
    """``autostart``: configure and activate at start (the lifecycle node's transitions, at once); false: start
    unconfigured, commanding nothing until configured and activated (ftc-ros lifecycle set /controller ...)
    """
    detection_enabled: bool
    """``detection.enabled``: fault detection from the law's estimate, on /controller/diagnostics"""
    detection_observer_threshold: float
    """``detection.observer_threshold``: AFTC: |M phi_hat| above this is a fault [Nm]"""
    detection_nn_threshold: float
    """``detection.nn_threshold``: NN-S-TSMC: |zeta_hat| above this is a fault [Nm]"""
    detection_hold_time: float
    """``detection.hold_time``: for at least this long [s]"""
    detection_settle_time: float
    """``detection.settle_time``: after a law switch, the new law's detector arms once the blend is over and this
    long more has passed (its estimator starts from zero mid-run, and its transient is no fault) [s]
    """
    command_interface: str
    """``command_interface``: joint_state: sensor_msgs/JointState on /joint_commands, effort by name, stamped with
    the state it answers (lockstep needs it); ros2_control: std_msgs/Float64MultiArray in the order of joints,
    no stamp, as effort_controllers/JointGroupEffortController takes it (realtime)
    """
    command_topic: str
    """``command_topic``: topic of the commands; empty: /joint_commands (joint_state) or
    /effort_controller/commands (ros2_control)
    """
    joints: tuple[str, ...]
    """``joints``: order of the values of a ros2_control command (the effort controller's joints parameter): the
    robot's controlled joints, each once; empty: the model's order
    """
    events: tuple[str, ...]
    """``events``: changes scheduled at sim times (--event): the node applies its own at the first control period
    whose time is >= T
    """

@dataclass(frozen=True)
class TrajectoryParams(NodeRecord):
    """/trajectory's parameters (``ftc-ros param describe trajectory NAME``)."""

    NODE = "trajectory"

    control_period: float
    """``control_period``: spacing of the reference samples [s]"""
    trajectory_amplitude: tuple[float, ...]
    """``trajectory.amplitude``: A of Eq. 45 per joint [rad]"""
    trajectory_omega: float
    """``trajectory.omega``: omega of Eq. 45 [rad/s]"""
    trajectory_offset: tuple[float, ...]
    """``trajectory.offset``: c of Eq. 45 per joint [rad]"""
    horizon: float
    """``horizon``: seconds of reference in each /reference message [s]"""
    robot_description_file: str
    """``robot_description_file``: URDF of the arm"""
    cpu_affinity: tuple[int, ...]
    """``cpu_affinity``: CPUs every thread of the process may run on (as ros2_control's cpu_affinity), set at
    start; [-1]: the operating system's choice (ftc-ros experiment --pin: the lockstep ping-pong on one CPU, the
    recorder on another)
    """
    events: tuple[str, ...]
    """``events``: changes scheduled at sim times (--event): the node applies its own at the first control period
    whose time is >= T
    """

@dataclass(frozen=True)
class LinkParams(NodeRecord):
    """/link's parameters (``ftc-ros param describe link NAME``)."""

    NODE = "link"

    control_period: float
    """``control_period``: control period [s]"""
    link_mode: str
    """``link.mode``: lockstep: delays in control periods (deterministic); realtime: in seconds, with jitter,
    duplication and reordering
    """
    link_state_delay_periods: int
    """``link.state_delay_periods``: lockstep: the controller sees state k - this"""
    link_command_delay_periods: int
    """``link.command_delay_periods``: lockstep: the plant applies command k - this"""
    link_state_drop: float
    """``link.state_drop``: a state lost (the controller keeps the last)"""
    link_command_drop: float
    """``link.command_drop``: a command lost (the plant keeps the last)"""
    link_seed: int
    """``link.seed``: seed of the link's draws"""
    link_state_delay: float
    """``link.state_delay``: realtime: delay of /joint_states [s]"""
    link_command_delay: float
    """``link.command_delay``: realtime: delay of /joint_commands [s]"""
    link_jitter: float
    """``link.jitter``: realtime: extra uniform delay in [0, jitter] [s]"""
    link_duplicate: float
    """``link.duplicate``: realtime: a message sent twice"""
    link_reorder: float
    """``link.reorder``: realtime: a message swapped with the next"""

@dataclass(frozen=True)
class RecorderParams(NodeRecord):
    """/recorder's parameters (``ftc-ros param describe recorder NAME``)."""

    NODE = "recorder"

    output: str
    """``output``: bag directory (default bag_<date>_<time>)"""
    cpu_affinity: tuple[int, ...]
    """``cpu_affinity``: CPUs every thread of the process may run on (as ros2_control's cpu_affinity), set at
    start; [-1]: the operating system's choice (ftc-ros experiment --pin: the lockstep ping-pong on one CPU, the
    recorder on another)
    """
    topics: tuple[str, ...]
    """``topics``: topics to record"""
    metadata_file: str
    """``metadata_file``: YAML of extra run metadata to store (empty: none)"""
    parameter_nodes: tuple[str, ...]
    """``parameter_nodes``: nodes whose parameters are stored in the bag"""
    ready_file: str
    """``ready_file``: written (a line per topic, then `node NAME` per node on the graph) once this recorder has
    seen a publisher of every ready_topics topic for 1 s: a launcher starts the plant after it, so that no
    sample is lost to discovery (empty: none)
    """
    ready_topics: tuple[str, ...]
    """``ready_topics``: topics whose publishers must be seen before ready_file is written"""
    chunk_size: int
    """``chunk_size``: bytes of messages per MCAP chunk"""
    batch_period: float
    """``batch_period``: wall s between drains of the queues [s]"""
    flush_period: float
    """``flush_period``: wall s between writes of the chunk in progress to disk (what a kill may lose) [s]"""
    stop_when_done: bool
    """``stop_when_done``: finish the bag and exit once the plant says its run is done (state done on
    /fault_status) and the states up to its last step are written, or after done_grace; false: record until
    stopped (Ctrl-C)
    """
    done_grace: float
    """``done_grace``: stop_when_done: wall s without a new state, after the plant's end, before a bag that is not
    complete is finished as it is [s]
    """
    queue_depth: int
    """``queue_depth``: messages each topic's reliable queue holds between drains (1 s at 1 kHz; lockstep needs
    recorder_lead; a deeper queue lets the graph's DDS histories grow: docs/performance-notes.md, Memory)
    """

@dataclass(frozen=True)
class FoxgloveParams(NodeRecord):
    """/foxglove's parameters (``ftc-ros param describe foxglove NAME``)."""

    NODE = "foxglove"

    port: int
    """``port``: WebSocket port (foxglove_bridge's default 8765; 0: any free port, logged)"""
    host: str
    """``host``: address to listen on (127.0.0.1: this machine only; 0.0.0.0: the network)"""
    topics: tuple[str, ...]
    """``topics``: topics to serve (besides the derived /tf and /tf_static)"""
    parameter_nodes: tuple[str, ...]
    """``parameter_nodes``: nodes whose parameters Foxglove's Parameters panel lists and sets"""
    drain_period: float
    """``drain_period``: wall s between drains of the subscriptions [s]"""
    queue_depth: int
    """``queue_depth``: messages each subscription holds between drains"""
    backlog: int
    """``backlog``: messages buffered per client; a slow client loses its oldest, the graph never waits"""
    writable: tuple[str, ...]
    """``writable``: /<node>.<name> patterns (fnmatch: * and ?) a live-view client may set, e.g.
    /controller.control_law; [""]: none, the view is read-only; a value set still passes the node's own rules
    """
    allowed_origins: tuple[str, ...]
    """``allowed_origins``: Origin headers of WebSocket upgrades that may connect (a web page elsewhere is refused,
    HTTP 403); none: a client that sends no Origin (every non-browser client)
    """
