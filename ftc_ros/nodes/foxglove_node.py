"""foxglove_node: the running graph, live in Foxglove, over its WebSocket protocol (foxglove-sdk).

Like foxglove_bridge: every topic of the run is a channel with its ros2msg schema, its CDR bytes
passed through as received (not re-encoded); ``/tf`` and ``/tf_static`` are derived from
``/joint_states`` and the URDF of ``/robot_description`` (robot_state_publisher's convention,
Pinocchio forward kinematics), so the 3D panel draws the arm; the server's time is ``/clock``.
The Parameters capability lists the ``parameter_nodes``' parameters as ``/<node>.<name>`` and
sets them through the node's own services, so a refusal comes back with the node's reason (as
a status message). The subscriptions are drained every ``drain_period`` from a node that no
executor waits on, and a slow or vanished client only loses its own oldest messages (the SDK's
per-client backlog): the graph never waits for the view.
"""

from __future__ import annotations

import sys
import threading

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter as RosParameter
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import deserialize_message

from ..params.rules import check
from ..params.schema import FOXGLOVE_DEFAULTS, FOXGLOVE_RULES, node_params
from ..wire.cdr import header_stamp_ns, parse_joint_state
from ..wire.tfmsg import TfDeriver, encode_tf, parse_string, schema_for
from ..wire.topics import DERIVED_TOPICS, LATCHED_TOPICS, RUN_TOPICS
from .common import Inbox, declare_all, get_message, node_main

DEFAULTS = FOXGLOVE_DEFAULTS


def foxglove_docs() -> dict[str, str]:
    return node_params("foxglove").docs()


SET_TIMEOUT_S = 5.0


def ros_value(value, current):
    """A value from Foxglove (JSON numbers are floats) in the type the node declared."""
    if isinstance(current, bool) or not isinstance(value, float):
        return value
    if isinstance(current, int) and value.is_integer():
        return int(value)
    return value


class FoxgloveNode(Node):
    """The /foxglove node."""

    def __init__(self):
        super().__init__("foxglove")
        declare_all(self, DEFAULTS, tuple(DEFAULTS), foxglove_docs())
        get = lambda n: self.get_parameter(n).value  # noqa: E731
        check(FOXGLOVE_RULES, {n: get(n) for n in DEFAULTS})   # every value against its rule, one message format
        try:
            import foxglove
        except ImportError:
            raise ValueError("foxglove_node needs the foxglove-sdk package: pip install 'ftc_ros[live]' "
                               "(./scripts/setup-venv installs it)") from None
        self.fg = foxglove
        self.values: dict[str, object] = {}        # "/node.name" -> value, as the nodes hold them
        self.lock = threading.Lock()
        self.param_nodes = list(get("parameter_nodes"))
        self.param_clients = {n: AsyncParameterClient(self, n) for n in self.param_nodes}
        try:
            self.server = foxglove.start_server(
                name="ftc_ros", host=get("host"), port=int(get("port")),
                capabilities=[foxglove.Capability.Parameters, foxglove.Capability.Time],
                server_listener=ParameterBridge(self), supported_encodings=["cdr"],
                message_backlog_size=int(get("backlog")))
        except Exception as exc:  # noqa: BLE001 - the SDK raises its own error types
            raise ValueError(f"cannot serve Foxglove on {get('host')}:{get('port')}: {exc} (port in use? "
                               f"choose another with -p port:=N)") from None
        self.channels = {}
        for topic in get("topics"):
            self.channels[topic] = self._channel(topic, RUN_TOPICS[topic])
        for topic, type_name in DERIVED_TOPICS.items():
            self.channels[topic] = self._channel(topic, type_name)
        self.latched: dict[str, bytes] = {}
        self.tf, self.sim_now = TfDeriver(), 0
        self.inbox = Inbox(self, "foxglove_inbox", {t: RUN_TOPICS[t] for t in get("topics")}, get("queue_depth"),
                           LATCHED_TOPICS, latched_depth=1)
        self.event_type = get_message("rcl_interfaces/msg/ParameterEvent")
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(float(get("drain_period")), self.drain, clock=wall)
        self.create_timer(1.0, self.refresh_parameters, clock=wall)
        self.get_logger().info(f"serving the graph to Foxglove at ws://{get('host')}:{self.server.port} "
                               f"({len(self.channels)} channels)")

    def _channel(self, topic: str, type_name: str):
        schema = self.fg.Schema(name=type_name, encoding="ros2msg", data=schema_for(type_name).encode())
        return self.fg.Channel(topic, message_encoding="cdr", schema=schema)

    # ----- data --------------------------------------------------------------------------------
    def drain(self) -> None:
        """Pass every waiting message on (log time = sim time), with /tf derived from the states."""
        for _, topic, _, data, _ in self.inbox.take():
            if topic in ("/clock", "/joint_states"):
                stamp = header_stamp_ns(data)
                if stamp > self.sim_now:
                    self.sim_now = stamp
                    self.server.broadcast_time(stamp)
            self.channels[topic].log(data, log_time=self.sim_now)
            if topic in LATCHED_TOPICS:
                self.latched[topic] = data
            if topic == "/robot_description" and self.tf.poses is None:
                self.tf.start(parse_string(data))
                self.latched["/tf_static"] = encode_tf(self.tf.poses.static_transforms(), self.sim_now)
                self.channels["/tf_static"].log(self.latched["/tf_static"], log_time=self.sim_now)
            elif topic == "/joint_states" and self.tf.poses is not None:
                tf = self.tf.encode(parse_joint_state(data))
                if tf is not None:
                    self.channels["/tf"].log(tf, log_time=self.sim_now)
            elif topic == "/parameter_events":
                self.note_event(deserialize_message(data, self.event_type))

    def resend_latched(self, topic: str) -> None:
        """A client that subscribes late to a transient-local topic gets its last sample."""
        if topic in self.latched:
            self.channels[topic].log(self.latched[topic], log_time=self.sim_now)

    # ----- parameters --------------------------------------------------------------------------
    def refresh_parameters(self) -> None:
        """The parameter_nodes' parameters into the cache (and to subscribed clients)."""
        for node, client in self.param_clients.items():
            if client.services_are_ready():
                client.list_parameters(callback=lambda f, n=node, c=client: self._got_names(n, c, f))

    def _got_names(self, node, client, fut) -> None:
        names = list(fut.result().result.names)
        client.get_parameters(names, callback=lambda f: self._got_values(node, names, f))

    def _got_values(self, node, names, fut) -> None:
        changed = {}
        with self.lock:
            for name, v in zip(names, fut.result().values):
                key, value = f"{node}.{name}", _plain(parameter_value_to_python(v))
                if self.values.get(key, object()) != value:
                    self.values[key] = changed[key] = value
        if changed:
            self.server.publish_parameter_values([self.fg.Parameter(k, value=v) for k, v in changed.items()])

    def note_event(self, event) -> None:
        if event.node not in self.param_clients:
            return
        changed = {f"{event.node}.{p.name}": _plain(parameter_value_to_python(p.value))
                   for p in (*event.new_parameters, *event.changed_parameters)}
        with self.lock:
            self.values.update(changed)
        if changed:
            self.server.publish_parameter_values([self.fg.Parameter(k, value=v) for k, v in changed.items()])

    def get_values(self, names: list[str]) -> list:
        with self.lock:
            items = {k: v for k, v in self.values.items() if not names or k in names}
        return [self.fg.Parameter(k, value=v) for k, v in sorted(items.items())]

    def set_value(self, key: str, value) -> str | None:
        """Set ``/<node>.<name>`` through the node's own services; the refusal's reason, or None."""
        node, _, name = key.partition(".")
        if node not in self.param_clients:
            return f"{key}: not a parameter of {', '.join(self.param_nodes)}"
        with self.lock:
            current = self.values.get(key)
        done, box = threading.Event(), {}

        def finished(fut):
            box["result"] = fut.result().results[0]
            done.set()
        try:
            param = RosParameter(name, value=ros_value(value, current))
        except (TypeError, ValueError) as exc:
            return f"{key}: cannot send {value!r}: {exc}"
        self.param_clients[node].set_parameters([param], callback=finished)
        if not done.wait(SET_TIMEOUT_S):
            return f"{key}: {node} did not answer in {SET_TIMEOUT_S:g} s"
        result = box["result"]
        if not result.successful:
            return f"{key}: {result.reason}"
        with self.lock:
            self.values[key] = _plain(param.value)
        return None

    def close(self) -> None:
        """Stop serving: the server and the inbox."""
        self.server.stop()
        self.inbox.destroy()


def _plain(value):
    return list(value) if not isinstance(value, (str, bool, int, float, type(None))) else value


def _listener_base():
    try:
        import foxglove
        return foxglove.ServerListener
    except ImportError:
        return object


class ParameterBridge(_listener_base()):
    """Foxglove's Parameters capability on top of the nodes' parameter services."""

    def __init__(self, node: FoxgloveNode):
        self.node = node

    def on_get_parameters(self, client, param_names, request_id=None):
        return self.node.get_values(list(param_names))

    def on_set_parameters(self, client, parameters, request_id=None):
        """Foxglove's Parameters panel set ``/<node>.<name>``: through that node's own services (its rules
        decide); a refusal goes back to the client as a status with the node's reason."""
        for p in parameters:
            reason = self.node.set_value(p.name, p.get_value())
            if reason:
                self.node.get_logger().warning(f"Foxglove set refused: {reason}")
                self.node.server.publish_status(reason, self.node.fg.StatusLevel.Error)
        return self.node.get_values([p.name for p in parameters])

    def on_subscribe(self, client, channel):
        self.node.resend_latched(channel.topic)


def main(argv: list[str] | None = None) -> int:
    return node_main("foxglove_node", __doc__, lambda: DEFAULTS, FoxgloveNode, argv, docs=foxglove_docs())


if __name__ == "__main__":
    sys.exit(main())
