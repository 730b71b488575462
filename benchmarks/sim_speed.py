"""Simulator speed: a 10-minute 4-a-side half with scripted chase-the-ball controllers.

Rows (all measured in this run; "x real" is simulated seconds per CPU second of this process,
because the machine is shared; the wall-clock figure is printed beside it):

- physics only (baseline): the pymunk space with 8 robots steered straight at the ball, no
  rules, no observations, no log;
- physics + rules: the full match's time in applying commands, stepping pymunk, odometry and
  the game controller (the target is >= 300x);
- physics + rules + radio + log: the whole simulator, i.e. the full match minus the time spent
  building observations and running the controllers;
- full match: everything, including the 8 scripted controllers and their observations.

The match runs twice with one seed; both runs must print the same log hash.
Last line: JSON with ``realtime_factor`` (physics + rules alone, CPU time) and ``log_sha256``.
"""

from __future__ import annotations

import json
import math
import time

from sim2d.config import MatchConfig, RulesConfig
from sim2d.match import Match
from sim2d.physics import Physics, cp
from sim2d.scripted import chase_team

SEED = 2008
HALF = 600.0


def config() -> MatchConfig:
    return MatchConfig(rules=RulesConfig(halves=1, half_duration=HALF))


def physics_only(seconds: float) -> tuple[float, float, float]:
    """Baseline: step the space with robots driven at the ball; (simulated, wall, cpu) s."""
    cfg = config()
    physics = Physics(cfg)
    for i in range(8):
        physics.add_robot()
        physics.place_robot(i, -2.5 + 0.7 * i, (-1) ** i * 0.8, 0.0)
    physics.set_ball(0.0, 0.0, 1.0, 0.7)
    dt = 1.0 / cfg.timing.cognition_hz
    sub = dt / cfg.timing.physics_substeps
    ticks = round(seconds / dt)
    controls = [rb.control_ptr for rb in physics.robots]
    start, cpu = time.perf_counter(), time.process_time()
    for tick in range(ticks):
        bx, by = physics.ball_xy
        for (x, y, _), control in zip(physics.poses, controls, strict=True):
            d = math.hypot(bx - x, by - y) or 1.0
            cp.cpBodySetVelocity(control, (0.3 * (bx - x) / d, 0.3 * (by - y) / d))
        if tick % 150 == 0:  # keep the ball moving
            physics.set_ball_velocity(1.5 * math.cos(tick), 1.5 * math.sin(tick))
        for _ in range(cfg.timing.physics_substeps):
            physics.step(sub)
        physics.snapshot()
    return ticks * dt, time.perf_counter() - start, time.process_time() - cpu


def full_match() -> tuple[Match, float, float]:
    cfg = config()
    match = Match(cfg, SEED, chase_team(cfg, talk=True))
    start, cpu = time.perf_counter(), time.process_time()
    match.run()
    return match, time.perf_counter() - start, time.process_time() - cpu


def main() -> None:
    runs = [full_match() for _ in range(2)]  # one seed twice: the hashes must agree
    hashes = [m.result().log.sha256() for m, _, _ in runs]
    match, wall, cpu = min(runs, key=lambda r: r[2])  # the faster run (the machine is shared)
    result = match.result()
    sim = result.time
    prof = result.profile
    # phases are timed with the wall clock; their CPU share scales with the whole run's
    to_cpu = cpu / wall
    core = prof["physics"] + prof["rules"]
    simulator = core + prof["radio"] + prof["log"]
    base_sim, base_wall, base_cpu = min((physics_only(sim) for _ in range(2)), key=lambda r: r[2])
    rows = [
        ("physics only (baseline)", base_sim, base_wall, base_cpu),
        ("physics + rules (target >= 300x)", sim, core, core * to_cpu),
        ("physics + rules + radio + log", sim, simulator, simulator * to_cpu),
        ("full match (8 scripted controllers)", sim, wall, cpu),
    ]
    base_rtf = base_sim / base_cpu
    print(f"sim2d speed: one {HALF:.0f} s half, 4 vs 4, seed {SEED}, {result.ticks} ticks")
    print("best of two runs each; x real = simulated s per second of this process's CPU time")
    print("(x wall uses the wall clock, which counts the time other processes held the CPU)")
    header = f"{'configuration':38} {'sim s':>7} {'wall s':>7} {'cpu s':>7}"
    print(f"{header} {'x wall':>7} {'x real':>7} {'/ base':>7}")
    for name, s, w, c in rows:
        ratio = s / c / base_rtf
        print(f"{name:38} {s:7.1f} {w:7.2f} {c:7.2f} {s / w:7.0f} {s / c:7.0f} {ratio:7.2f}")
    print(
        "phases (wall s): "
        + ", ".join(f"{k} {v:.2f}" for k, v in prof.items())
        + f"; score {result.score}; radio sent {match.radio.sent}, delivered "
        f"{match.radio.delivered}"
    )
    same = "same" if hashes[0] == hashes[1] else "DIFFERENT"
    print(f"log sha256 run 1 {hashes[0]}")
    print(f"log sha256 run 2 {hashes[1]}  ({same})")
    factor = round(sim / (core * to_cpu), 1)
    print(json.dumps({"realtime_factor": factor, "log_sha256": hashes[0]}))


if __name__ == "__main__":
    main()
