"""A minimal client of Foxglove's WebSocket protocol (``foxglove.websocket.v1``), for tests and benchmarks.

It speaks what Foxglove's app speaks: subprotocol negotiation, ``serverInfo`` and ``advertise``,
``subscribe`` by channel id, binary message frames (opcode 1: subscription id, log time, payload)
and time frames (opcode 2), and the parameter operations. Needs the ``websockets`` package.
"""

from __future__ import annotations

import asyncio
import json
import struct
import threading
from collections import defaultdict

SUBPROTOCOL = "foxglove.websocket.v1"


class LiveClient:
    """Connects in a background thread; ``messages[topic]`` collects (log_time_ns, payload bytes)."""

    def __init__(self, url: str, topics: list[str] | None = None, connect_timeout: float = 30.0,
                 subprotocol: str = SUBPROTOCOL, origin: str | None = None):
        self.url, self.wanted, self.connect_timeout = url, topics, connect_timeout
        self.subprotocol_offered, self.origin = subprotocol, origin
        self.channels: dict[str, dict] = {}
        self.messages: dict[str, list[tuple[int, bytes]]] = defaultdict(list)
        self.times: list[int] = []
        self.json: list[dict] = []
        self.server_info: dict = {}
        self.connected, self.ended = threading.Event(), threading.Event()
        self.error: Exception | None = None
        self._loop = asyncio.new_event_loop()
        self._stop: asyncio.Event | None = None
        self._out: asyncio.Queue | None = None
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        try:
            self._loop.run_until_complete(self._main())
        except Exception as exc:  # noqa: BLE001 - kept for the caller (a refused handshake, say)
            self.error = exc
        finally:
            self.ended.set()

    async def _connect(self):
        """The connection, retried while the server is still starting (up to ``connect_timeout``)."""
        import websockets
        deadline = self._loop.time() + self.connect_timeout
        while True:
            try:
                return await websockets.connect(self.url, subprotocols=[self.subprotocol_offered], max_size=None,
                                              origin=self.origin)
            except OSError:
                if self._loop.time() > deadline:
                    raise
                await asyncio.sleep(0.2)

    async def _main(self) -> None:
        import websockets
        self._stop, self._out = asyncio.Event(), asyncio.Queue()
        async with await self._connect() as ws:
            self.subprotocol = ws.subprotocol
            by_sub: dict[int, str] = {}
            sender = asyncio.create_task(self._send(ws))
            try:
                while not self._stop.is_set():
                    try:
                        frame = await asyncio.wait_for(ws.recv(), 0.2)
                    except TimeoutError:
                        continue
                    except websockets.exceptions.ConnectionClosed:   # the server went away: the client ends
                        break
                    if isinstance(frame, bytes):
                        if frame[0] == 1:
                            sub, log_ns = struct.unpack_from("<IQ", frame, 1)
                            self.messages[by_sub[sub]].append((log_ns, bytes(frame[13:])))
                        elif frame[0] == 2:
                            self.times.append(struct.unpack_from("<Q", frame, 1)[0])
                        continue
                    msg = json.loads(frame)
                    if msg["op"] == "serverInfo":
                        self.server_info = msg
                    elif msg["op"] == "advertise":
                        subs = []
                        for ch in msg["channels"]:
                            self.channels[ch["topic"]] = ch
                            if self.wanted is None or ch["topic"] in self.wanted:
                                sid = len(by_sub) + 1
                                by_sub[sid] = ch["topic"]
                                subs.append({"id": sid, "channelId": ch["id"]})
                        if subs:
                            await ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
                        self.connected.set()
                    else:
                        self.json.append(msg)
            finally:
                sender.cancel()

    async def _send(self, ws) -> None:
        while True:
            await ws.send(json.dumps(await self._out.get()))

    def send(self, message: dict) -> None:
        """Send a JSON operation (e.g. ``{"op": "setParameters", ...}``)."""
        self._loop.call_soon_threadsafe(self._out.put_nowait, message)

    def close(self) -> None:
        if self._stop is not None:
            self._loop.call_soon_threadsafe(self._stop.set)
        self.thread.join(timeout=5)
