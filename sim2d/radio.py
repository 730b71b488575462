"""Team radio: byte messages to teammates with a send rate, latency, loss and size limit."""

from __future__ import annotations

import heapq
import random
from collections.abc import Sequence

from sim2d.config import RadioConfig
from sim2d.controller import Message, RobotId

SENT, TOO_LONG, TOO_SOON, NOT_BYTES = "sent", "too_long", "too_soon", "not_bytes"


class Radio:
    """Broadcasts within a team; every random draw comes from one seeded stream.

    Robots are addressed by their position in ``robots`` internally (hashing the frozen
    ``RobotId`` dataclass on every message would dominate the cost).
    """

    def __init__(self, config: RadioConfig, robots: list[RobotId], seed: int) -> None:
        self.config = config
        self.robots = list(robots)
        self.rng = random.Random(f"{seed}:radio")
        self._index = {rid: i for i, rid in enumerate(self.robots)}
        self._mates = [
            [j for j, other in enumerate(self.robots) if other.team == rid.team and j != i]
            for i, rid in enumerate(self.robots)
        ]
        self._queue: list[tuple[float, int, Sequence[int], Message]] = []
        self._order = 0
        self._next_send = [0.0] * len(self.robots)
        self.sent = 0
        self.delivered = 0
        self.lost = 0
        self.rejected = 0

    def index(self, rid: RobotId) -> int:
        return self._index[rid]

    def send(self, sender: RobotId | int, payload: object, time: float) -> str:
        """Queue ``payload`` for the sender's teammates; the status tells what happened."""
        c = self.config
        i = sender if isinstance(sender, int) else self._index[sender]
        if time + 1e-9 < self._next_send[i]:
            self.rejected += 1
            return TOO_SOON
        if not isinstance(payload, bytes | bytearray):
            self.rejected += 1
            return NOT_BYTES
        if len(payload) > c.max_bytes:
            self.rejected += 1
            return TOO_LONG
        self._next_send[i] = time + 1.0 / c.send_rate_hz
        self.sent += 1
        message = Message(self.robots[i].number, bytes(payload))
        mates, jitter = self._mates[i], c.latency_jitter
        self._order += 1
        if not jitter:  # one entry for all teammates
            heapq.heappush(self._queue, (time + c.latency, self._order, mates, message))
        else:
            rng = self.rng
            for j in mates:
                delay = c.latency + rng.random() * jitter
                heapq.heappush(self._queue, (time + delay, self._order, (j,), message))
        return SENT

    def deliver_indexed(self, time: float) -> list[list[Message]] | None:
        """Messages that arrived by ``time`` per robot index (None when there are none).

        Loss is drawn here, once per recipient, in delivery order.
        """
        queue = self._queue
        limit = time + 1e-9
        if not queue or queue[0][0] > limit:
            return None
        out: list[list[Message]] = [[] for _ in self.robots]
        loss, rng = self.config.loss, self.rng
        while queue and queue[0][0] <= limit:
            _, _, recipients, message = heapq.heappop(queue)
            for j in recipients:
                if loss and rng.random() < loss:
                    self.lost += 1
                    continue
                out[j].append(message)
                self.delivered += 1
        return out

    def deliver(self, time: float) -> dict[RobotId, list[Message]]:
        """Messages that arrived by ``time``, per recipient, in arrival order."""
        out = self.deliver_indexed(time)
        if out is None:
            return {}
        return {self.robots[j]: ms for j, ms in enumerate(out) if ms}
