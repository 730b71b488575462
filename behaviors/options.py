"""The soccer agent's settings: every tuning number of the agent, with its unit."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class AgentOptions:
    """How one robot's agent runs; times in s, distances in m, angles in rad."""

    # -- the modes and the cycle
    perception: str = "geometric"  # camera mode, see behaviors.sensors.PERCEPTION_MODES
    acoustic: bool = True  # detect teammates' acoustic codes (and emit the own one)
    cognition_hz: float = 10.0  # perception, world models and behaviour; motion runs between
    motion_every_ticks: int = 2  # between cycles, motion runs on every n-th simulator tick
    overlay: bool = False  # draw estimates in videos (costs log space)
    goalie_number: int = 1  # the robot that plays in goal (the simulator's rule book: 1)

    # -- the engine's team play
    synchronization_ticks: int = 2  # cycles a capacity/synchronized state must be wanted first
    priority_at_ball: int = 10000  # engine priority at zero approach cost; 1 less per mm of it

    # -- the team messages
    message_interval: float = 0.1  # s between team messages (the radio allows 10 per second)
    message_max_age: float = 0.6  # s a teammate's message stays valid
    mate_ball_max_age: float = 0.5  # s: older ball sightings of a teammate are not fused
    trusted_mate_sigma: float = 0.15  # m: position spread of a well-localised teammate
    untrusted_mate_sigma: float = 1.0  # m: ... and of one that is not

    # -- what the robot believes
    start_position_spread: float = 0.2  # m: the pose box about the start place of a half
    start_heading_spread: float = 0.2  # rad
    uncertain_sigma: float = 0.35  # m: position uncertainty above which we scan for landmarks
    ball_seen_within: float = 0.5  # s: the own camera saw the ball this recently: "seen"
    own_ball_memory: float = 2.0  # s the own ball model is preferred to the team ball

    # -- opponents and obstacles (from the camera's robot percepts)
    contest_radius: float = 0.5  # m: an opponent this close to the ball contests it
    open_radius: float = 0.8  # m: a robot with no opponent this close is open for a pass
    obstacle_radius: float = 0.6  # m: robots this close are obstacles for walking

    # -- passes
    pass_min_advance: float = 0.3  # m a receiver must stand further up the field than the passer
    pass_min_distance: float = 0.7  # m between passer and receiver
    pass_max_distance: float = 2.5  # m

    # -- motion
    kick_ball_seen_within: float = 0.4  # s: kick only at a ball the camera saw this recently
    line_margin: float = 0.05  # m inside the field lines where walking outwards stops
    sound_interval: float = 1.5  # s at least between two acoustic emissions
