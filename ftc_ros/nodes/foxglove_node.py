"""foxglove_node: the running graph, live in Foxglove, over its WebSocket protocol.

Like foxglove_bridge: every topic of the run is a channel with its ros2msg schema, its CDR bytes
passed through as received (not re-encoded); ``/tf`` and ``/tf_static`` are derived from
``/joint_states`` and the URDF of ``/robot_description`` (robot_state_publisher's convention,
Pinocchio forward kinematics), so the 3D panel draws the arm, or, where tf2_msgs is installed,
passed through from the plant, the graph's one source of them; the server's time is ``/clock``.
The server is :class:`~ftc_ros.wire.live_server.LiveServer` (``foxglove.websocket.v1`` and
``foxglove.sdk.v1``; an upgrade whose ``Origin`` is not in ``allowed_origins`` is refused).

The Parameters capability lists the ``parameter_nodes``' parameters as ``/<node>.<name>``; it is
read-only unless the owner opens it: only names matching a ``writable`` pattern may be set, and a
value set goes through the node's own services, so its rules still decide and a refusal comes back
with the node's reason (as a status message). A node that does not answer costs that request an
error after ``SET_TIMEOUT_S``, never the stream. The subscriptions are drained every
``drain_period`` from a node that no executor waits on, and a slow or vanished client only loses
its own oldest messages: the graph never waits for the view.
"""

from __future__ import annotations

import concurrent.futures
import fnmatch
import ipaddress
import sys
import threading

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter as RosParameter
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import deserialize_message

from ..arm.kinematics import TfDeriver
from ..params.schema import FOXGLOVE_DEFAULTS, FOXGLOVE_RULES, node_params
from ..rules import check
from ..wire.cdr import header_stamp_ns, parse_joint_state
from ..wire.live_server import LiveServer
from ..wire.tfmsg import encode_tf, parse_string, schema_for
from ..wire.topics import DERIVED_TOPICS, LATCHED_TOPICS, RUN_TOPICS
from .common import Inbox, declare_all, destroyed_if_refused, get_message, node_main, tf_on_graph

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


def is_writable(key: str, patterns: list[str]) -> bool:
    """Whether ``/<node>.<name>`` matches one of the owner's ``writable`` patterns (fnmatch)."""
    return any(p and fnmatch.fnmatchcase(key, p) for p in patterns)


def is_loopback(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def _done(reason: str | None) -> concurrent.futures.Future:
    future: concurrent.futures.Future = concurrent.futures.Future()
    future.set_result(reason)
    return future


class FoxgloveNode(Node):
    """The /foxglove node."""

    @destroyed_if_refused
    def __init__(self, **kwargs):
        super().__init__("foxglove", **kwargs)
        declare_all(self, DEFAULTS, tuple(DEFAULTS), foxglove_docs())
        get = lambda n: self.get_parameter(n).value  # noqa: E731
        check(FOXGLOVE_RULES, {n: get(n) for n in DEFAULTS})   # every value against its rule, one message format
        try:
            import websockets  # noqa: F401 - the optional dependency (extra live)
        except ImportError:
            raise ValueError("foxglove_node needs the websockets package: pip install 'ftc_ros[live]' "
                             "(./scripts/setup-venv installs it)") from None
        self.values: dict[str, object] = {}        # "/node.name" -> value, as the nodes hold them
        self.lock = threading.Lock()
        self.param_nodes = list(get("parameter_nodes"))
        self.writable = [p for p in get("writable") if p]
        self.param_clients = {n: AsyncParameterClient(self, n) for n in self.param_nodes}
        host = get("host")
        try:
            self.server = LiveServer("ftc_ros", host, int(get("port")), origins=list(get("allowed_origins")),
                                     backlog=int(get("backlog")), get_parameters=self.get_values,
                                     set_parameter=self.set_value, set_timeout=SET_TIMEOUT_S,
                                     on_subscribe=self.resend_latched)
        except OSError as exc:
            raise ValueError(f"cannot serve Foxglove on {host}:{get('port')}: {exc} (port in use? "
                             f"choose another with -p port:=N)") from None
        self.channels = {}
        for topic in get("topics"):
            self.channels[topic] = self._channel(topic, RUN_TOPICS[topic])
        for topic, type_name in DERIVED_TOPICS.items():
            self.channels[topic] = self._channel(topic, type_name)
        self.latched: dict[str, bytes] = {}
        graph_tf = tf_on_graph()   # with tf2_msgs, /tf and /tf_static come from the graph (the plant's)
        self.tf, self.sim_now = (None if graph_tf else TfDeriver()), 0
        topics = {t: RUN_TOPICS[t] for t in get("topics")} | (DERIVED_TOPICS if graph_tf else {})
        self.inbox = Inbox(self, "foxglove_inbox", topics, get("queue_depth"), (*LATCHED_TOPICS, "/tf_static"),
                           latched_depth=1)
        self.event_type = get_message("rcl_interfaces/msg/ParameterEvent")
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(float(get("drain_period")), self.drain, clock=wall)
        self.create_timer(1.0, self.refresh_parameters, clock=wall)
        writes = ", ".join(self.writable) if self.writable else "none (read-only)"
        self.get_logger().info(f"serving the graph to Foxglove at ws://{host}:{self.server.port} "
                               f"({len(self.channels)} channels); clients may set: {writes}")
        if not is_loopback(host):
            self.get_logger().warning(
                f"listening on {host}, not a loopback address: any machine that reaches port {self.server.port} "
                f"sees every topic and parameter" + (f" and may set {writes}" if self.writable else "")
                + " (no authentication; Origin checks stop browsers only)")

    def _channel(self, topic: str, type_name: str) -> int:
        return self.server.add_channel(topic, type_name, schema_for(type_name))

    # ----- data --------------------------------------------------------------------------------
    def drain(self) -> None:
        """Pass every waiting message on (log time = sim time), with /tf derived from the states."""
        log = self.server.log
        for _, topic, _, data, _ in self.inbox.take():
            if topic in ("/clock", "/joint_states"):
                stamp = header_stamp_ns(data)
                if stamp > self.sim_now:
                    self.sim_now = stamp
                    self.server.broadcast_time(stamp)
            log(self.channels[topic], data, self.sim_now)
            if topic in LATCHED_TOPICS or topic == "/tf_static":
                self.latched[topic] = data
            if self.tf is not None and topic == "/robot_description" and self.tf.poses is None:
                self.tf.start(parse_string(data))
                self.latched["/tf_static"] = encode_tf(self.tf.poses.static_transforms(), self.sim_now)
                log(self.channels["/tf_static"], self.latched["/tf_static"], self.sim_now)
            elif self.tf is not None and topic == "/joint_states" and self.tf.poses is not None:
                tf = self.tf.encode(parse_joint_state(data))
                if tf is not None:
                    log(self.channels["/tf"], tf, self.sim_now)
            elif topic == "/parameter_events":
                self.note_event(deserialize_message(data, self.event_type))
        self.server.flush()

    def resend_latched(self, topic: str) -> None:
        """A client that subscribes late to a transient-local topic gets its last sample."""
        if topic in self.latched:
            self.server.log(self.channels[topic], self.latched[topic], self.sim_now)
            self.server.flush()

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
        self._update({f"{node}.{name}": _plain(parameter_value_to_python(v))
                      for name, v in zip(names, fut.result().values)})

    def _update(self, values: dict) -> None:
        with self.lock:
            changed = {k: v for k, v in values.items() if self.values.get(k, object()) != v}
            self.values.update(changed)
        if changed:
            self.server.publish_parameters(changed)

    def note_event(self, event) -> None:
        if event.node in self.param_clients:
            self._update({f"{event.node}.{p.name}": _plain(parameter_value_to_python(p.value))
                          for p in (*event.new_parameters, *event.changed_parameters)})

    def get_values(self, names: list[str]) -> dict:
        with self.lock:
            return {k: v for k, v in self.values.items() if not names or k in names}

    def set_value(self, key: str, value) -> concurrent.futures.Future:
        """Set ``/<node>.<name>`` through the node's own services, if the owner allows it: a future of
        the refusal's reason, or None. Never blocks (it is called from the server's loop)."""
        node, _, name = key.partition(".")
        if node not in self.param_clients:
            return _done(f"{key}: not a parameter of {', '.join(self.param_nodes)}")
        if not is_writable(key, self.writable):
            return _done(f"{key}: not writable from the live view (the owner opens it with /foxglove's "
                         f"writable parameter, e.g. -p writable:=['{key}'])")
        if not self.param_clients[node].services_are_ready():
            return _done(f"{key}: {node} does not answer")
        with self.lock:
            current = self.values.get(key)
        try:
            param = RosParameter(name, value=ros_value(value, current))
        except (TypeError, ValueError) as exc:
            return _done(f"{key}: cannot send {value!r}: {exc}")
        out: concurrent.futures.Future = concurrent.futures.Future()

        def finished(fut):
            if out.cancelled():
                return
            result = fut.result().results[0]
            if result.successful:
                self._update({key: _plain(param.value)})
            out.set_result(None if result.successful else f"{key}: {result.reason}")
        self.param_clients[node].set_parameters([param], callback=finished)
        return out

    def close(self) -> None:
        """Stop serving: the server and the inbox."""
        self.server.stop()
        self.inbox.destroy()


def _plain(value):
    return list(value) if not isinstance(value, (str, bool, int, float, type(None))) else value


def main(argv: list[str] | None = None) -> int:
    return node_main("foxglove_node", __doc__, lambda: DEFAULTS, FoxgloveNode, argv, docs=foxglove_docs())


if __name__ == "__main__":
    sys.exit(main())
