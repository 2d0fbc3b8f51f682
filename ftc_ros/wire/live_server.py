"""A server of Foxglove's WebSocket protocol on ``websockets``, without ROS: the live view's wire.

It speaks ``foxglove.websocket.v1`` (what foxglove_bridge serves, and what Foxglove, Lichtblick
and older Foxglove Studio offer) and ``foxglove.sdk.v1`` (the same operations under the SDK's
name): ``serverInfo``, ``advertise``, ``subscribe``/``unsubscribe``, binary message frames
(opcode 1: subscription id, log time, payload), time frames (opcode 2), and the parameter
operations (``getParameters``, ``setParameters``, ``subscribeParameterUpdates``), with ``status``
messages for refusals.

What it guarantees, and why it is ours rather than foxglove-sdk's (which has no hook for the
``Origin`` or the subprotocol) or foxglove-websocket's (which awaits every client in turn, so one
slow client stalls all):

- A WebSocket upgrade whose ``Origin`` is not in ``origins`` is refused (HTTP 403) before any
  message: a web page open in the user's browser cannot reach a loopback server.
  :data:`NO_ORIGIN` stands for a client that sends no ``Origin`` (every non-browser client).
- Each client has its own bounded backlog and its own writer task: a slow or vanished client only
  loses its own oldest messages; :meth:`LiveServer.log` never blocks the caller (the graph).
- A ``setParameters`` runs as a task of its own, bounded in number per client and in time
  (``set_timeout``): a node that does not answer costs that request an error status, never the
  stream or another client.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import itertools
import json
import logging
import struct
import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

SUBPROTOCOLS = ("foxglove.websocket.v1", "foxglove.sdk.v1")
NO_ORIGIN = "none"                       # in ``origins``: a client that sends no Origin header
CAPABILITIES = ["parameters", "parametersSubscribe", "time"]
MAX_SETS_IN_FLIGHT = 4                   # per client
ERROR, WARNING, INFO = 2, 1, 0           # status levels of the protocol

log = logging.getLogger("ftc_ros.live")

#: ``get(names) -> {name: value}`` (all when ``names`` is empty) and ``set(name, value) -> future of
#: the refusal's reason or None``: what the server asks of its owner for the Parameters capability.
GetParameters = Callable[[list[str]], dict[str, Any]]
SetParameter = Callable[[str, Any], "concurrent.futures.Future[str | None]"]


@dataclass
class Channel:
    """One advertised topic: its id, and its ros2msg schema."""

    id: int
    topic: str
    schema_name: str
    schema: str
    encoding: str = "cdr"
    schema_encoding: str = "ros2msg"

    def advert(self) -> dict:
        return {"id": self.id, "topic": self.topic, "encoding": self.encoding, "schemaName": self.schema_name,
                "schema": self.schema, "schemaEncoding": self.schema_encoding}


@dataclass
class _Client:
    """A connection: its subscriptions, its bounded data backlog, its control messages."""

    ws: Any
    backlog: int
    subscriptions: dict[int, int] = field(default_factory=dict)   # channel id -> subscription id
    param_subs: set[str] = field(default_factory=set)
    data: deque = None                                            # binary frames, oldest dropped
    control: deque = field(default_factory=deque)                 # JSON text, never dropped
    wake: asyncio.Event = field(default_factory=asyncio.Event)
    sets_in_flight: int = 0
    dropped: int = 0

    def __post_init__(self):
        self.data = deque(maxlen=self.backlog)

    def push(self, frame: bytes) -> None:
        if len(self.data) == self.backlog:
            self.dropped += 1
        self.data.append(frame)


def origin_allowed(origin: str | None, origins: list[str]) -> bool:
    """Whether an upgrade with this ``Origin`` header (None: none sent) may connect."""
    return (NO_ORIGIN if origin is None else origin) in origins


def parameter_json(name: str, value: Any) -> dict:
    """A parameter as the protocol carries it; doubles typed ``float64`` so clients keep them doubles."""
    out = {"name": name, "value": value}
    if isinstance(value, float):
        out["type"] = "float64"
    elif isinstance(value, list) and value and all(isinstance(v, float) for v in value):
        out["type"] = "float64_array"
    return out


class LiveServer:
    """The server in a thread of its own; every public method may be called from any thread."""

    def __init__(self, name: str, host: str, port: int, *, origins: list[str], backlog: int,
                 get_parameters: GetParameters, set_parameter: SetParameter, set_timeout: float = 5.0,
                 on_subscribe: Callable[[str], None] | None = None):
        self.name, self.host, self.origins, self.backlog = name, host, list(origins), backlog
        self.get_parameters, self.set_parameter, self.set_timeout = get_parameters, set_parameter, set_timeout
        self.on_subscribe = on_subscribe
        self.channels: dict[int, Channel] = {}
        self.clients: tuple[_Client, ...] = ()
        self.refused_origins = 0
        self._ids = itertools.count(1)
        self._loop = asyncio.new_event_loop()
        self._server = None
        started: concurrent.futures.Future = concurrent.futures.Future()
        self._thread = threading.Thread(target=self._run, args=(port, started), name="live_server", daemon=True)
        self._thread.start()
        self.port = started.result()     # raises the bind error (a port in use) in the caller

    # ----- the loop ----------------------------------------------------------------------------
    def _run(self, port: int, started: concurrent.futures.Future) -> None:
        asyncio.set_event_loop(self._loop)
        try:
            self._server = self._loop.run_until_complete(self._serve(port))
        except Exception as exc:  # noqa: BLE001 - handed to the caller as it is
            started.set_exception(exc)
            return
        started.set_result(self._server.sockets[0].getsockname()[1])
        self._loop.run_forever()

    async def _serve(self, port: int):
        from websockets.asyncio.server import serve
        origins = [None if o == NO_ORIGIN else o for o in self.origins]
        return await serve(self._connection, self.host, port, origins=origins,
                           subprotocols=list(SUBPROTOCOLS), process_request=self._note_origin,
                           compression=None, max_size=1 << 20)

    def _note_origin(self, connection, request):
        if not origin_allowed(request.headers.get("Origin"), self.origins):
            self.refused_origins += 1
            log.warning("refused a live-view connection from Origin %r (allowed: %s)",
                        request.headers.get("Origin"), ", ".join(self.origins))
        return None           # websockets itself answers 403 to an Origin not allowed

    def stop(self) -> None:
        """Close every connection and the listening socket; returns when the thread has ended."""
        if self._server is None or not self._loop.is_running():
            return

        async def close():
            self._server.close()
            await self._server.wait_closed()
            self._loop.stop()
        asyncio.run_coroutine_threadsafe(close(), self._loop)
        self._thread.join(timeout=10)

    # ----- what the owner calls ----------------------------------------------------------------
    def add_channel(self, topic: str, schema_name: str, schema: str) -> int:
        channel = Channel(next(self._ids), topic, schema_name, schema)
        self.channels[channel.id] = channel
        self._to_all({"op": "advertise", "channels": [channel.advert()]})
        return channel.id

    def log(self, channel_id: int, payload: bytes, log_time: int) -> None:
        """Queue a message for every client subscribed to the channel (call :meth:`flush` after a batch)."""
        for client in self.clients:
            sub = client.subscriptions.get(channel_id)
            if sub is not None:
                client.push(struct.pack("<BIQ", 1, sub, log_time) + payload)

    def broadcast_time(self, stamp_ns: int) -> None:
        frame = struct.pack("<BQ", 2, stamp_ns)
        for client in self.clients:
            client.push(frame)

    def flush(self) -> None:
        """Wake the writers of every client with something queued."""
        if self.clients:
            self._loop.call_soon_threadsafe(self._wake_all)

    def publish_parameters(self, values: dict[str, Any]) -> None:
        """Changed values to the clients that subscribed to them."""
        for client in self.clients:
            mine = [parameter_json(k, v) for k, v in values.items() if k in client.param_subs]
            if mine:
                self._send_json(client, {"op": "parameterValues", "parameters": mine})

    def publish_status(self, message: str, level: int = ERROR) -> None:
        self._to_all({"op": "status", "level": level, "message": message})

    # ----- inside the loop ---------------------------------------------------------------------
    def _wake_all(self) -> None:
        for client in self.clients:
            if client.data or client.control:
                client.wake.set()

    def _send_json(self, client: _Client, message: dict) -> None:
        client.control.append(json.dumps(message, separators=(",", ":")))
        self._loop.call_soon_threadsafe(client.wake.set)

    def _to_all(self, message: dict) -> None:
        for client in self.clients:
            self._send_json(client, message)

    async def _connection(self, ws) -> None:
        client = _Client(ws, self.backlog)
        self._send_json(client, {"op": "serverInfo", "name": self.name, "capabilities": CAPABILITIES,
                                 "supportedEncodings": ["cdr"], "metadata": {}, "sessionId": None})
        self._send_json(client, {"op": "advertise", "channels": [c.advert() for c in self.channels.values()]})
        self.clients = (*self.clients, client)
        writer = asyncio.create_task(self._writer(client))
        try:
            async for raw in ws:
                if isinstance(raw, str):
                    self._on_text(client, raw)
        except Exception as exc:  # noqa: BLE001 - a broken connection ends that client only
            log.info("live-view client %s closed: %s", ws.remote_address, exc)
        finally:
            self.clients = tuple(c for c in self.clients if c is not client)
            writer.cancel()

    async def _writer(self, client: _Client) -> None:
        """Send the client's control messages first, then its data, as fast as it takes them."""
        while True:
            await client.wake.wait()
            client.wake.clear()
            while client.control or client.data:
                while client.control:
                    await client.ws.send(client.control.popleft())
                if client.data:
                    await client.ws.send(client.data.popleft())

    def _on_text(self, client: _Client, raw: str) -> None:
        try:
            msg = json.loads(raw)
            op = msg["op"]
        except (ValueError, KeyError, TypeError):
            self._send_json(client, {"op": "status", "level": WARNING, "message": "not a JSON operation"})
            return
        if op == "subscribe":
            for sub in msg.get("subscriptions", []):
                channel = self.channels.get(sub.get("channelId"))
                if channel is not None:
                    client.subscriptions = {**client.subscriptions, channel.id: int(sub["id"])}
                    if self.on_subscribe:
                        self.on_subscribe(channel.topic)
        elif op == "unsubscribe":
            gone = set(msg.get("subscriptionIds", []))
            client.subscriptions = {c: s for c, s in client.subscriptions.items() if s not in gone}
        elif op == "getParameters":
            values = self.get_parameters(list(msg.get("parameterNames", [])))
            self._send_json(client, {"op": "parameterValues", "id": msg.get("id"),
                                     "parameters": [parameter_json(k, v) for k, v in sorted(values.items())]})
        elif op == "subscribeParameterUpdates":
            client.param_subs |= set(msg.get("parameterNames", []))
        elif op == "unsubscribeParameterUpdates":
            client.param_subs -= set(msg.get("parameterNames", []))
        elif op == "setParameters":
            if client.sets_in_flight >= MAX_SETS_IN_FLIGHT:
                self._send_json(client, {"op": "status", "level": ERROR, "message":
                                         f"refused: {MAX_SETS_IN_FLIGHT} parameter requests already waiting"})
                return
            client.sets_in_flight += 1
            self._loop.create_task(self._set(client, msg))
        else:
            self._send_json(client, {"op": "status", "level": WARNING, "message": f"unsupported operation {op!r}"})

    async def _set(self, client: _Client, msg: dict) -> None:
        """Each parameter through the owner's ``set_parameter``, bounded in time; refusals as status."""
        try:
            names = []
            for p in msg.get("parameters", []):
                name = str(p.get("name"))
                names.append(name)
                reason = await self._set_one(name, p.get("value"))
                if reason:
                    log.warning("live-view set refused: %s", reason)
                    self._send_json(client, {"op": "status", "level": ERROR, "message": reason})
            if msg.get("id") is not None:
                values = self.get_parameters(names) if names else {}
                self._send_json(client, {"op": "parameterValues", "id": msg["id"],
                                         "parameters": [parameter_json(k, v) for k, v in values.items()]})
        finally:
            client.sets_in_flight -= 1

    async def _set_one(self, name: str, value: Any) -> str | None:
        future = self.set_parameter(name, value)
        try:
            return await asyncio.wait_for(asyncio.wrap_future(future), self.set_timeout)
        except TimeoutError:
            future.cancel()
            return f"{name}: no answer in {self.set_timeout:g} s"
