"""Team radio: byte messages to teammates with a send rate, latency, loss and size limit."""

from __future__ import annotations

import heapq
import random

from sim2d.config import RadioConfig
from sim2d.controller import Message, RobotId

SENT, TOO_LONG, TOO_SOON, NOT_BYTES = "sent", "too_long", "too_soon", "not_bytes"


class Radio:
    """Broadcasts within a team; every random draw comes from one seeded stream."""

    def __init__(self, config: RadioConfig, robots: list[RobotId], seed: int) -> None:
        self.config = config
        self.robots = list(robots)
        self.rng = random.Random(f"{seed}:radio")
        self._queue: list[tuple[float, int, RobotId, Message]] = []
        self._order = 0
        self._next_send: dict[RobotId, float] = {}
        self.sent = 0
        self.delivered = 0
        self.lost = 0
        self.rejected = 0

    def send(self, sender: RobotId, payload: object, time: float) -> str:
        """Queue ``payload`` for the sender's teammates; the status tells what happened."""
        c = self.config
        if not isinstance(payload, bytes | bytearray):
            self.rejected += 1
            return NOT_BYTES
        if len(payload) > c.max_bytes:
            self.rejected += 1
            return TOO_LONG
        if time + 1e-9 < self._next_send.get(sender, 0.0):
            self.rejected += 1
            return TOO_SOON
        self._next_send[sender] = time + 1.0 / c.send_rate_hz
        self.sent += 1
        message = Message(sender.number, bytes(payload))
        rng = self.rng
        for other in self.robots:
            if other.team != sender.team or other == sender:
                continue
            if c.loss and rng.random() < c.loss:
                self.lost += 1
                continue
            delay = c.latency + (rng.random() * c.latency_jitter if c.latency_jitter else 0.0)
            self._order += 1
            heapq.heappush(self._queue, (time + delay, self._order, other, message))
        return SENT

    def deliver(self, time: float) -> dict[RobotId, list[Message]]:
        """Messages that arrived by ``time``, per recipient, in arrival order."""
        out: dict[RobotId, list[Message]] = {}
        queue = self._queue
        while queue and queue[0][0] <= time + 1e-9:
            _, _, recipient, message = heapq.heappop(queue)
            out.setdefault(recipient, []).append(message)
            self.delivered += 1
        return out
