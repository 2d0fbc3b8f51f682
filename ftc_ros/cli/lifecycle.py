"""``ftc-ros lifecycle get|set|list NODE [TRANSITION]``: ``ros2 lifecycle`` without ros2cli.

Talks to a managed node's standard ``lifecycle_msgs`` services (``<node>/get_state``,
``<node>/change_state``, ``<node>/get_available_transitions``), as ``ros2 lifecycle`` does, and
prints what it prints: ``get`` the state (``active [3]``), ``set`` the outcome of a transition
named by its label (``configure``, ``activate``, ``deactivate``, ``cleanup``, ``shutdown``) or id,
``list`` the transitions available from the current state. A refused or unknown transition is
exit code 1.
"""

from __future__ import annotations

import sys

from .argtypes import real
from .services import call, session


def _service(node: str, name: str) -> str:
    return f"{node.rstrip('/')}/{name}" if node.startswith("/") else f"/{node.rstrip('/')}/{name}"


def _transitions(rclpy, helper, node: str, timeout: float) -> list:
    from lifecycle_msgs.srv import GetAvailableTransitions
    res = call(rclpy, helper, GetAvailableTransitions, _service(node, "get_available_transitions"),
               GetAvailableTransitions.Request(), timeout)
    return list(res.available_transitions)


def _get(rclpy, helper, args) -> int:
    from lifecycle_msgs.srv import GetState
    state = call(rclpy, helper, GetState, _service(args.node, "get_state"), GetState.Request(), args.timeout)
    print(f"{state.current_state.label} [{state.current_state.id}]")
    return 0


def _list(rclpy, helper, args) -> int:
    for t in _transitions(rclpy, helper, args.node, args.timeout):
        print(f"- {t.transition.label} [{t.transition.id}]\n\tStart: {t.start_state.label}\n"
              f"\tGoal: {t.goal_state.label}")
    return 0


def _set(rclpy, helper, args) -> int:
    from lifecycle_msgs.msg import Transition
    from lifecycle_msgs.srv import ChangeState
    if not args.transition:
        print("lifecycle set needs TRANSITION (a label such as configure or activate, or an id)", file=sys.stderr)
        return 2
    available = _transitions(rclpy, helper, args.node, args.timeout)
    chosen = next((t.transition for t in available if args.transition in (t.transition.label,
                                                                           str(t.transition.id))), None)
    if chosen is None:
        print("Unknown transition requested, available ones are:")
        for t in available:
            print(f"- {t.transition.label} [{t.transition.id}]")
        return 1
    req = ChangeState.Request(transition=Transition(id=chosen.id, label=chosen.label))
    res = call(rclpy, helper, ChangeState, _service(args.node, "change_state"), req, args.timeout)
    print("Transitioning successful" if res.success else "Transitioning failed")
    return 0 if res.success else 1


def cmd_lifecycle(args) -> int:
    """``ftc-ros lifecycle get|set|list``: ``ros2 lifecycle``'s services and output."""
    try:
        with session("ftc_ros_lifecycle_client") as (rclpy, helper):
            return {"get": _get, "set": _set, "list": _list}[args.action](rclpy, helper, args)
    except TimeoutError as exc:
        print(str(exc), file=sys.stderr)
        return 1


def register(sub) -> None:
    p = sub.add_parser("lifecycle", help="get or set a managed node's state (like ros2 lifecycle)",
                       description="get, set or list the lifecycle state and transitions of a managed node "
                                   "(/controller) through the standard lifecycle_msgs services, as ros2 "
                                   "lifecycle does.")
    p.add_argument("action", choices=["get", "set", "list"], help="what to do")
    p.add_argument("node", help="node name, e.g. /controller")
    p.add_argument("transition", nargs="?", help="set: configure, activate, deactivate, cleanup, shutdown (or an id)")
    p.add_argument("--timeout", type=real(hi=1e6), default=10.0, help="seconds to wait for the node (default 10)")
    p.set_defaults(func=cmd_lifecycle)
