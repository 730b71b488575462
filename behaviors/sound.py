"""The robot's acoustic code: hearing the teammates' codes, emitting the own one."""

from __future__ import annotations

import math

from behaviors.options import AgentOptions
from perception.percepts import AcousticDetection
from sim2d.config import MatchConfig
from sim2d.controller import RobotId, SensorFrame


class Sound:
    """Acoustic robot detection (when ``options.acoustic``) and the own code's emissions."""

    def __init__(self, team: str, number: int, config: MatchConfig, options: AgentOptions) -> None:
        self.team, self.number = team, number
        self.interval = options.sound_interval
        self.detector = None
        if options.acoustic:
            from perception.acoustic import AcousticDetector

            self.detector = AcousticDetector(
                RobotId(team, number), range(1, config.robots_per_team + 1), field=config.field
            )
        self.last_emission = -math.inf  # s
        self._requested = False  # the behaviour asked for a sound in the last cycle
        self._heard: set[tuple[int, float]] = set()  # (teammate, start) of the emissions heard

    @property
    def on(self) -> bool:
        return self.detector is not None

    def listen(self, frame: SensorFrame) -> list[AcousticDetection]:
        """Detections of the teammates' codes, computed once per new teammate emission."""
        new = {
            (s.sender.number, s.start_time)
            for s in frame.sounds
            if s.sender.team == self.team and s.sender.number != self.number
        }
        if self.detector is None or not new - self._heard:
            return []
        self._heard = new
        return self.detector.detect(frame)

    def emit(self, requested: bool, time: float) -> bool:
        """Whether to emit the own code now: when the behaviour starts asking for it, at most
        once an ``interval``; never while acoustic detection is off."""
        emit = False
        if requested and not self._requested and time - self.last_emission > self.interval:
            emit = self.detector is not None
            self.last_emission = time
        self._requested = requested
        return emit
