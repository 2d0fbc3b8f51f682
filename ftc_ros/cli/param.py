"""``ftc-ros param get|set|list|describe NODE [NAME] [VALUE]``: ``ros2 param`` without ros2cli.

Talks to the node's standard parameter services (``<node>/get_parameters``, ``set_parameters``,
``list_parameters``) and prints what ``ros2 param`` prints. Values are parsed as YAML, as
``ros2 param set`` does (``80.0`` is a double, ``80`` an integer, ``[1.0, 2.0]`` a double array).
"""

from __future__ import annotations

import sys

from ..params.schema import node_params
from ..wire import yamlio
from .argtypes import real
from .services import session, wait

#: How long ``describe`` looks for a running node before it describes one of ours from the package:
#: a node started a moment ago is discovered within about 1-3 s here.
DESCRIBE_WAIT_S = 3.0
TYPE_NAMES = {1: "Boolean", 2: "Integer", 3: "Double", 4: "String", 5: "Byte array", 6: "Boolean array",
              7: "Integer array", 8: "Double array", 9: "String array"}


def _value_of(msg_value):
    from rclpy.parameter import parameter_value_to_python
    value = parameter_value_to_python(msg_value)
    return list(value) if not isinstance(value, (str, bool, int, float)) and value is not None else value


def _client(helper, node_name: str, timeout: float):
    """The node's parameter client, once its services answer (waited for up to ``timeout`` s)."""
    from rclpy.parameter_client import AsyncParameterClient
    client = AsyncParameterClient(helper, node_name)
    if not client.wait_for_services(timeout_sec=timeout):
        raise TimeoutError(f"node {node_name} not found (its parameter services did not answer in {timeout:g} s)")
    return client


def cmd_param(args) -> int:
    """``ftc-ros param get|set|list|describe``: ``ros2 param``'s services and output (``--offline`` describe: no
    node)."""
    if args.action == "describe" and args.offline:
        return _describe_offline(args)
    if args.action == "set" and args.value is not None:   # an unparsable value: one line, before any waiting
        args.parsed = yamlio.loads(args.value, f"param set {args.name}")
    wait_s = args.timeout if args.timeout is not None else (DESCRIBE_WAIT_S if args.action == "describe" else 10.0)
    with session("ftc_ros_param_client") as (rclpy, helper):
        try:
            client = _client(helper, args.node, wait_s)
        except TimeoutError as exc:
            if args.action == "describe":   # our own nodes can be described from the package
                print(f"{exc}; described from the installed package instead", file=sys.stderr)
                return _describe_offline(args)
            print(str(exc), file=sys.stderr)
            return 1
        try:
            args.timeout = wait_s
            return {"get": _get, "set": _set, "list": _list, "describe": _describe}[args.action](rclpy, helper,
                                                                                                client, args)
        except TimeoutError as exc:
            print(str(exc), file=sys.stderr)
            return 1


def _get(rclpy, helper, client, args) -> int:
    if not args.name:
        print("param get needs NAME", file=sys.stderr)
        return 2
    res = wait(rclpy, helper, client.get_parameters([args.name]), args.timeout)
    value = res.values[0] if res.values else None
    if value is None or value.type == 0:
        print("Parameter not set.")
        return 1
    print(f"{TYPE_NAMES.get(value.type, 'Unknown')} value is: {_value_of(value)}")
    return 0


def _set(rclpy, helper, client, args) -> int:
    from rclpy.parameter import Parameter
    if not args.name or args.value is None:
        print("param set needs NAME and VALUE", file=sys.stderr)
        return 2
    value = args.parsed
    if isinstance(value, list) and value and all(isinstance(v, (int, float)) for v in value) \
            and any(isinstance(v, float) for v in value):
        value = [float(v) for v in value]
    try:
        param = Parameter(args.name, value=value)
    except (TypeError, ValueError) as exc:
        print(f"Setting parameter failed: cannot send {args.value!r}: {exc}")
        return 1
    res = wait(rclpy, helper, client.set_parameters([param]), args.timeout)
    result = res.results[0]
    if result.successful:
        print("Set parameter successful")
        return 0
    print(f"Setting parameter failed: {result.reason}")
    return 1


def _describe(rclpy, helper, client, args) -> int:
    """What ``ros2 param describe`` prints, from the node's describe_parameters service."""
    if not args.name:
        print("param describe needs NAME", file=sys.stderr)
        return 2
    res = wait(rclpy, helper, client.describe_parameters([args.name]), args.timeout)
    if not res.descriptors or res.descriptors[0].type == 0:
        print(f"Parameter not set: {args.name}")
        return 1
    d = res.descriptors[0]
    print(f"Parameter name: {d.name}\n  Type: {TYPE_NAMES.get(d.type, 'Unknown')}\n  Description: {d.description}\n"
          f"  Constraints:\n    Read only: {str(d.read_only).lower()}")
    return 0


def _describe_offline(args) -> int:
    """The same description from :mod:`ftc_ros.params.schema` (no running node needed), plus the default."""
    if not args.name:
        print("param describe needs NAME", file=sys.stderr)
        return 2
    d = node_params(args.node).describe(args.name)
    unit = f" [{d['unit']}]" if d["unit"] else ""
    print(f"Parameter name: {d['name']}\n  Type: {d['type']}\n  Description: {d['doc']}{unit}\n"
          f"  Allowed: {d['allowed']}\n  Default: {d['default']!r}\n  Constraints:\n"
          f"    Read only: {str(d['read_only']).lower()}" + "".join(f"\n    Also: {a}" for a in d["also"]))
    return 0


def _list(rclpy, helper, client, args) -> int:
    res = wait(rclpy, helper, client.list_parameters(), args.timeout)
    for name in sorted(res.result.names):
        print(f"  {name}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("param", help="get, set, list or describe a node's parameters (like ros2 param)",
                       description="get, set, list or describe the parameters of a running node through its "
                                   "parameter services, as ros2 param does. describe also works without a "
                                   "running node for /plant, /controller and /trajectory (--offline, or when the "
                                   "node does not answer).")
    p.add_argument("action", choices=["get", "set", "list", "describe"], help="what to do")
    p.add_argument("node", help="node name, e.g. /controller")
    p.add_argument("name", nargs="?", help="parameter name, e.g. nn_stsmc.eta (get, set, describe)")
    p.add_argument("value", nargs="?", help="set: the value, parsed as YAML (6 is an integer, which a double "
                                            "parameter takes as 6.0; [1.0, 2.0] a double array)")
    p.add_argument("--timeout", type=real(hi=1e6), default=None,
                   help=f"seconds to wait for the node (default 10; describe {DESCRIBE_WAIT_S:g}, then the package's "
                        "own description of /plant, /controller and /trajectory)")
    p.add_argument("--offline", action="store_true", help="describe: from the installed package, without asking "
                                                          "a running node")
    p.set_defaults(func=cmd_param)
