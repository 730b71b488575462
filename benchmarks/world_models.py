"""World-model figures on seeded runs: MCI vs particle localisation, team ball, kidnap recovery.

Percepts come from ``perception.geometric`` (the fast camera mode with its fitted noise model,
whose errors last from frame to frame while the view changes little, as the image mode's do;
``--perception geometric-fresh`` draws them afresh every frame; ``--perception image`` renders
the images and runs the vision) on true poses of robots walking to random waypoints with noisy
odometry; the world models' expected noise is read from the same noise model. The seeds run in
parallel (``--jobs``) and are reported per block of four and pooled; the image mode runs on its
own seeds beside them (``--image-seeds``, 0: none). ``--plots DIR`` also writes PNG figures
(matplotlib, the ``plots`` extra). Prints tables, then one JSON line.

    .venv/bin/python benchmarks/world_models.py [--seconds 40] [--seeds 16] [--first-seed 1]
        [--image-seeds 4] [--kidnaps 5] [--jobs 2] [--plots DIR]
        [--perception geometric|geometric-fresh|image]

Quick look: ``--seeds 4 --image-seeds 0``.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import multiprocessing
import statistics
import sys
import time
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Any

# this folder holds scripts named like the packages (perception.py): import the packages
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import numpy as np  # noqa: E402

from behaviors.progress import Progress  # noqa: E402
from perception.geometric.fast_camera import GeometricPerception  # noqa: E402
from perception.geometric.noise import default_model  # noqa: E402
from perception.image.pipeline import ImagePerception  # noqa: E402
from perception.percepts import Percepts  # noqa: E402
from sim2d.controller import HeadState, Pose2D, RobotId, RobotTruth, SensorFrame  # noqa: E402
from sim2d.field import FieldGeometry  # noqa: E402
from sim2d.geometry import wrap_angle  # noqa: E402
from world import (  # noqa: E402
    ConstraintLocalizer,
    MciConfig,
    ParticleConfig,
    ParticleLocalizer,
    PoseBox,
    SensorNoise,
    TeamBallConfig,
    TeamBallModel,
    WorldModel,
    WorldModelConfig,
    best_ball,
)
from world.messages import BallMessage  # noqa: E402
from world.odometry import odometry_delta  # noqa: E402
from world.synthetic import Walker  # noqa: E402

DT = 1.0 / 30.0
RADIO = 3  # ticks between two messages of a robot (10 Hz)
FIELD = FieldGeometry()
CAMERA_HEIGHT, TILT = 0.25, 0.25


def noise_from_perception() -> SensorNoise:
    """The world models' expected noise: perception's fitted error tables, kind by kind."""
    return SensorNoise.from_error_model(default_model())


class Ball:
    """A rolling ball with friction, kicked somewhere every few seconds, bouncing off lines."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng, self.p, self.v, self.next_kick = rng, np.zeros(2), np.zeros(2), 1.0

    def step(self, t: float) -> tuple[float, float]:
        if t >= self.next_kick:
            angle = self.rng.uniform(-math.pi, math.pi)
            self.v = self.rng.uniform(0.4, 1.2) * np.array([math.cos(angle), math.sin(angle)])
            self.next_kick = t + self.rng.uniform(3.0, 6.0)
        self.p = self.p + self.v * DT
        self.v = self.v * math.exp(-0.8 * DT)
        for i, half in ((0, FIELD.half_length), (1, FIELD.half_width)):
            if abs(self.p[i]) > half - 0.1:
                self.p[i] = math.copysign(half - 0.1, self.p[i])
                self.v[i] = -self.v[i]
        return float(self.p[0]), float(self.p[1])


def head_pan(t: float, pose: Pose2D, ball: tuple[float, float], phase: float) -> float:
    """Track the ball two seconds out of three, scan for landmarks in the third."""
    if (t + phase) % 3.0 < 2.0:
        bearing = math.atan2(ball[1] - pose.y, ball[0] - pose.x) - pose.theta
        return max(-1.5, min(1.5, wrap_angle(bearing)))
    return 1.5 * math.sin(2 * math.pi * ((t + phase) % 3.0 - 2.0))


def frame(t: float, me: int, walkers: list[Walker], pan: float, ball) -> SensorFrame:  # noqa: ANN001
    robots = tuple(RobotTruth(RobotId("red", i + 1), w.pose) for i, w in enumerate(walkers))
    return SensorFrame(t, walkers[me].pose, HeadState(pan, TILT, CAMERA_HEIGHT), ball, robots)


def _mirror(m: BallMessage) -> BallMessage:
    """The message of a robot whose localisation is mirrored through the centre spot."""
    return replace(m, position=(-m.position[0], -m.position[1]))


def start_box(p: Pose2D, xy: float = 0.25, th: float = 0.25) -> PoseBox:
    return PoseBox(p.x - xy, p.x + xy, p.y - xy, p.y + xy, p.theta - th, p.theta + th)


def angle_error(a: float, b: float) -> float:
    return abs(wrap_angle(a - b))


def rmse(values: list[float]) -> float:
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else math.nan


@dataclass
class Recording:
    """A seeded run: per tick the true ball, and per robot its percepts, accumulated odometry
    and true pose. Perception runs once; the world models are evaluated on the recording."""

    starts: list[Pose2D]
    ticks: list[tuple[tuple[float, float], list[tuple[Percepts, Pose2D, Pose2D]]]]


CAMERAS = {
    "geometric": GeometricPerception,  # errors that last while the view changes little
    "geometric-fresh": partial(GeometricPerception, lasting_errors=False),
    "image": ImagePerception,
}
SETTLE_S = 2.0  # the first seconds of a run are not scored: the filters start
BALL_KNOWN_M = 0.3  # a ball estimate this close to the truth counts as knowing where it is
MCI_CLOSE_M = 0.1
MCI_LOCKED_M = 0.5  # an MCI estimate this far off while percepts are seen is locked on a wrong pose


@dataclass
class Track:
    """One robot's errors tick by tick (m; NaN: no estimate) and what it saw."""

    mci: list[float]
    pf: list[float]
    own: list[float]  # own ball model (NaN while it is not valid)
    team: list[float]  # the robot's team ball
    best: list[float]  # its best ball estimate (``world.best_ball``)
    sees_ball: list[bool]
    sees_field: list[bool]  # landmarks or line points

    @classmethod
    def empty(cls) -> Track:
        return cls([], [], [], [], [], [], [])


def record(seconds: float, seed: int, robots: int = 4, camera: str = "geometric") -> Recording:
    rng = np.random.default_rng(seed)
    starts = [Pose2D(-2.0 + 1.3 * i, (-1) ** i * 0.8, 0.5 * i) for i in range(robots)]
    walkers = [Walker(np.random.default_rng(seed * 100 + i), p) for i, p in enumerate(starts)]
    cams = [CAMERAS[camera](FIELD, seed=seed * 100 + i) for i in range(robots)]
    ball = Ball(rng)
    ticks = []
    for k in range(int(seconds / DT)):
        t = k * DT
        truth_ball = ball.step(t)
        robots_now = []
        for i, (w, cam) in enumerate(zip(walkers, cams, strict=True)):
            w.step(DT)
            pan = head_pan(t, w.pose, truth_ball, 0.7 * i)
            percepts = cam.perceive(frame(t, i, walkers, pan, truth_ball))
            robots_now.append((percepts, w.odometry, w.pose))
        ticks.append((truth_ball, robots_now))
    return Recording(starts, ticks)


def match(rec: Recording, noise: SensorNoise, timed: bool = True) -> dict:
    robots, starts = len(rec.starts), rec.starts
    config = WorldModelConfig(mci=MciConfig(noise=noise))
    models = [WorldModel(i + 1, FIELD, config, start_box(p)) for i, p in enumerate(starts)]
    pfs = [
        ParticleLocalizer(FIELD, ParticleConfig(noise=noise, seed=1 + i), start_box(p))
        for i, p in enumerate(starts)
    ]
    team = [TeamBallModel(field_geometry=FIELD) for _ in range(robots)]
    mirrored = [[TeamBallModel(field_geometry=FIELD) for _ in range(robots)] for _ in range(robots)]
    # the baseline: the team description's rule alone (no sender is ever distrusted)
    rule_only = TeamBallConfig(distrust_variance=0.0)
    plain = [[TeamBallModel(rule_only, FIELD) for _ in range(robots)] for _ in range(robots)]
    odo = [Pose2D() for _ in range(robots)]
    pending: list[list[tuple[int, BallMessage]]] = [[] for _ in range(robots)]
    out = {k: [] for k in ("mci_pos", "mci_th", "in_box", "pf_pos", "pf_th", "team", "team_m",
                           "avg", "team_m1", "team_m2", "team_m_plain")}  # fmt: skip
    tracks = [Track.empty() for _ in range(robots)]
    single: dict[int, list[float]] = {i: [] for i in range(robots)}
    by_robot: dict[int, list[float]] = {i: [] for i in range(robots)}
    mci_time = pf_time = 0.0
    replay: list[tuple] = []  # robot #1's percepts and motions, to time the filters alone
    for k, (truth_ball, robots_now) in enumerate(rec.ticks):
        t = k * DT
        messages: list[BallMessage] = []
        seeing: list[int] = []
        for i, (wm, pf) in enumerate(zip(models, pfs, strict=True)):
            percepts, odometry, p = robots_now[i]
            state = wm.update(percepts, odometry, dt=DT)
            t1 = time.perf_counter()
            motion = odometry_delta(odo[i], odometry) if k else Pose2D()
            est = pf.update(percepts, motion)
            if i == 0:
                replay.append((percepts, motion))
            pf_time += time.perf_counter() - t1
            odo[i] = odometry
            mci_time += wm.last_localization_seconds
            track = tracks[i]
            track.mci.append(math.hypot(state.pose.x - p.x, state.pose.y - p.y))
            track.pf.append(math.hypot(est.pose.x - p.x, est.pose.y - p.y))
            track.sees_ball.append(percepts.ball is not None)
            track.sees_field.append(bool(percepts.landmarks or percepts.line_points))
            own_ball = state.ball
            track.own.append(
                math.dist(own_ball.field_position, truth_ball) if own_ball.valid else math.nan
            )
            if t > 2.0:
                out["mci_pos"].append(math.hypot(state.pose.x - p.x, state.pose.y - p.y))
                out["mci_th"].append(angle_error(state.pose.theta, p.theta))
                out["in_box"].append(state.pose_box.contains(p.x, p.y, p.theta))
                out["pf_pos"].append(math.hypot(est.pose.x - p.x, est.pose.y - p.y))
                out["pf_th"].append(angle_error(est.pose.theta, p.theta))
            if percepts.ball is not None:  # sees the ball in this tick
                seeing.append(i)
            messages += send(k, i, wm, pending)
        # every robot keeps its own team ball: its own percepts each tick plus the radio;
        # mirrored[j][i]: robot i's team ball while robot j's localisation is mirrored
        errors, errors_m = [], []
        for i in range(robots):
            own = models[i].percept_message()
            mine = [own] if own is not None else []
            heard = [m for m in messages if m.sender != i + 1]
            tb = team[i].update(mine + heard, DT)
            if tb is not None:
                errors.append(math.dist(tb.position, truth_ball))
                by_robot[i].append(errors[-1])
            tracks[i].team.append(errors[-1] if tb is not None else math.nan)
            estimate = best_ball(models[i].state.ball, tb)
            tracks[i].best.append(math.nan if estimate is None else math.dist(estimate, truth_ball))
            for j in range(robots):
                if j == i:
                    continue
                flipped = [_mirror(m) if m.sender == j + 1 else m for m in heard]
                tbm = mirrored[j][i].update(mine + flipped, DT)
                tbp = plain[j][i].update(mine + flipped, DT)
                if tbm is not None and tbp is not None:
                    good = sum(1 for q in seeing if q != j)  # correctly localised, seeing
                    errors_m.append(
                        (
                            good,
                            math.dist(tbm.position, truth_ball),
                            math.dist(tbp.position, truth_ball),
                        )
                    )
        if len(seeing) >= 2 and t > 2.0 and errors:
            bx, by = truth_ball
            out["team"] += errors
            out["team_m"] += [e for _, e, _ in errors_m]
            out["team_m1"] += [e for good, e, _ in errors_m if good == 1]
            out["team_m2"] += [e for good, e, _ in errors_m if good >= 2]
            out["team_m_plain"] += [e for _, _, e in errors_m]
            pts = [models[i].state.ball.field_position for i in seeing]
            ax, ay = sum(q[0] for q in pts) / len(pts), sum(q[1] for q in pts) / len(pts)
            out["avg"].append(math.hypot(ax - bx, ay - by))
            for i in seeing:
                fx, fy = models[i].state.ball.field_position
                single[i].append(math.hypot(fx - bx, fy - by))
    updates = robots * len(rec.ticks)
    out["mci_ms_in_match"] = 1e3 * mci_time / updates
    out["pf_ms_in_match"] = 1e3 * pf_time / updates
    if timed:  # the replays cost a few seconds: once per benchmark is enough
        out["mci_ms"], out["pf_ms"] = time_filters(replay, starts[0], noise)
    out["single"] = {i: rmse(v) for i, v in single.items() if len(v) > 30}
    out["single_errors"] = single
    out["team_by_robot"] = {i: rmse(v) for i, v in by_robot.items()}
    out["resets"] = sum(wm.localizer.resets for wm in models)
    out["tracks"] = tracks
    return out


def send(k: int, i: int, wm: WorldModel, pending: list[list[tuple[int, BallMessage]]]) -> list:
    """Robot i's radio: a message every RADIO ticks carries its ball percepts since the last."""
    seen_now = wm.percept_message()
    if seen_now is not None:
        pending[i].append((k, seen_now))
    if k % RADIO != i % RADIO:
        return []
    sent = [replace(m, age=(k - tick) * DT) for tick, m in pending[i]]  # each as old as it is
    pending[i] = []
    return sent


def mirror_belief(loc: ConstraintLocalizer) -> None:
    """Carry the robot's belief to the mirror pose through the centre spot."""
    x0, x1, y0, y1, t0, t1 = loc.belief
    loc.belief = (-x1, -x0, -y1, -y0, t0 + math.pi, t1 + math.pi)
    if loc.point is not None:
        x, y, t = loc.point
        loc.point = (-x, -y, t + math.pi)


def mirrored_beliefs(rec: Recording, noise: SensorNoise, window: float = 8.0) -> list[float]:
    """Team ball errors (ticks with >= 2 robots seeing) while each robot in turn has its
    belief mirrored (robot j at 2 + window * j s): its teammates' team balls are evaluated
    until the next robot's turn, while the mirrored robot's MCI must notice on its own."""
    robots = len(rec.starts)
    config = WorldModelConfig(mci=MciConfig(noise=noise))
    models = [WorldModel(i + 1, FIELD, config, start_box(p)) for i, p in enumerate(rec.starts)]
    team = [TeamBallModel(field_geometry=FIELD) for _ in range(robots)]
    pending: list[list[tuple[int, BallMessage]]] = [[] for _ in range(robots)]
    errors: list[float] = []
    previous_turn = -1
    for k, (truth_ball, robots_now) in enumerate(rec.ticks):
        t = k * DT
        turn = int((t - 2.0) // window) if t >= 2.0 else -1
        if turn != previous_turn and 0 <= turn < robots:
            mirror_belief(models[turn].localizer)
        previous_turn = turn
        messages: list[BallMessage] = []
        seeing = []
        for i, wm in enumerate(models):
            percepts, odometry, _ = robots_now[i]
            wm.update(percepts, odometry, dt=DT)
            if percepts.ball is not None:
                seeing.append(i)
            messages += send(k, i, wm, pending)
        for i in range(robots):
            own = models[i].percept_message()
            tb = team[i].update(
                ([own] if own else []) + [m for m in messages if m.sender != i + 1], DT
            )
            if 0 <= turn < robots and i != turn and len(seeing) >= 2 and tb is not None:
                errors.append(math.dist(tb.position, truth_ball))
    return errors


def time_filters(replay: list[tuple], start: Pose2D, noise: SensorNoise) -> tuple[float, float]:
    """CPU ms per update of each localiser replaying one robot's run: the best of three
    replays, since other processes share the machine."""
    best = [math.inf, math.inf]
    for _ in range(3):
        loc = [
            ConstraintLocalizer(FIELD, MciConfig(noise=noise), start_box(start)),
            ParticleLocalizer(FIELD, ParticleConfig(noise=noise), start_box(start)),
        ]
        for j, localizer in enumerate(loc):
            began = time.process_time()
            for percepts, motion in replay:
                localizer.update(percepts, motion)
            best[j] = min(best[j], 1e3 * (time.process_time() - began) / len(replay))
    return best[0], best[1]


def kidnap(trials: int, seed: int, noise: SensorNoise, camera: str = "geometric") -> list[float]:
    """Seconds until the MCI error stays below 0.3 m (for 1 s) after a robot is carried away."""
    config = WorldModelConfig(mci=MciConfig(noise=noise))
    times: list[float] = []
    for trial in range(trials):
        rng = np.random.default_rng(seed * 1000 + trial)
        start = Pose2D(float(rng.uniform(-2, 2)), float(rng.uniform(-1.5, 1.5)), 0.0)
        w = Walker(np.random.default_rng(seed * 1000 + trial + 1), start)
        cam = CAMERAS[camera](FIELD, seed=seed * 1000 + trial)
        wm = WorldModel(1, FIELD, config, start_box(start))
        ball = (0.0, 0.0)
        carried_at, good_since, recovered = 6.0, None, math.inf
        for k in range(int(26.0 / DT)):
            t = k * DT
            if abs(t - carried_at) < DT / 2:
                p = w.pose
                w.teleport(Pose2D(-p.x, -p.y * 0.5 + 0.6, p.theta + 2.0))
            w.step(DT)
            pan = 1.5 * math.sin(2 * math.pi * t / 3.0)
            state = wm.update(cam.perceive(frame(t, 0, [w], pan, ball)), w.odometry, dt=DT)
            if t <= carried_at:
                continue
            err = math.hypot(state.pose.x - w.pose.x, state.pose.y - w.pose.y)
            if err < 0.3:
                good_since = t if good_since is None else good_since
                if t - good_since >= 1.0:
                    recovered = good_since - carried_at
                    break
            else:
                good_since = None
        times.append(recovered)
    return times


@dataclass
class SeedRun:
    """What one seeded run gives: ``match``'s figures and the mirrored-belief team ball errors."""

    seed: int
    camera: str
    figures: dict[str, Any]
    carried: list[float]


def run_seed(task: tuple[int, str, float, bool]) -> SeedRun:
    """Record one seed's run and evaluate the world models on it (a worker process's job)."""
    seed, camera, seconds, timed = task
    noise = noise_from_perception()
    rec = record(seconds, seed, camera=camera)
    figures = match(rec, noise, timed=timed)
    return SeedRun(seed, camera, figures, mirrored_beliefs(rec, noise, window=seconds / 4.5))


def locked_seconds(track: Track) -> float:
    """The longest stretch of MCI error above ``MCI_LOCKED_M``, counting the ticks in which
    field features were seen (ticks without any neither count nor end the stretch)."""
    longest = run = 0.0
    for k, (error, seen) in enumerate(zip(track.mci, track.sees_field, strict=True)):
        if k * DT <= SETTLE_S:
            continue
        if error <= MCI_LOCKED_M:
            run = 0.0
        elif seen:
            run += DT
            longest = max(longest, run)
    return longest


def share(hits: list[bool]) -> float:
    return sum(hits) / len(hits) if hits else math.nan


def summary(runs: list[SeedRun]) -> dict[str, float]:
    """The issue's figures over the runs' robots and scored ticks: team ball against the own
    ball while the robot sees it, ball knowledge per robot (the lowest robot's share), MCI
    closeness and the longest lock, both localisers' RMSE."""
    team_sq = own_sq = 0.0
    pairs = 0
    known, known_own, close, locked = [], [], [], 0.0
    mci, pf = [], []
    for run in runs:
        for track in run.figures["tracks"]:
            scored = range(int(SETTLE_S / DT) + 1, len(track.mci))
            for k in scored:
                own, team = track.own[k], track.team[k]
                if track.sees_ball[k] and not (math.isnan(own) or math.isnan(team)):
                    team_sq, own_sq, pairs = team_sq + team * team, own_sq + own * own, pairs + 1
            known.append(share([track.best[k] <= BALL_KNOWN_M for k in scored]))
            known_own.append(share([track.own[k] <= BALL_KNOWN_M for k in scored]))
            close += [track.mci[k] <= MCI_CLOSE_M for k in scored]
            mci += [track.mci[k] for k in scored]
            pf += [track.pf[k] for k in scored]
            locked = max(locked, locked_seconds(track))
    return {
        "teamball_vs_own_ratio": math.sqrt(team_sq / own_sq) if own_sq else math.nan,
        "ratio_ticks": pairs,
        "ball_known_share": min(known),
        "ball_known_share_own": min(known_own),
        "ball_known_share_mean": statistics.mean(known),
        "ball_known_share_own_mean": statistics.mean(known_own),
        "mci_within_0_1m_share": share(close),
        "mci_locked_s_max": locked,
        "mci_pos_rmse_m": rmse(mci),
        "pf_pos_rmse_m": rmse(pf),
    }


def blocks(runs: list[SeedRun], size: int = 4) -> list[list[SeedRun]]:
    return [runs[i : i + size] for i in range(0, len(runs), size)]


def print_summaries(title: str, rows: list[tuple[str, dict[str, float]]]) -> None:
    print(title)
    print(f"  {'seeds':<10}{'team/own':>9}{'known':>7}{'own':>7}{'MCI<0.1m':>9}"
          f"{'locked s':>9}{'MCI m':>8}{'PF m':>8}   (known: the lowest robot's share; "
          f"targets team/own <= 0.75, block <= 0.9; known >= 0.95; MCI<0.1m >= 0.95; "
          f"locked <= 2 s; MCI <= PF)")  # fmt: skip
    for name, f in rows:
        print(f"  {name:<10}{f['teamball_vs_own_ratio']:>9.3f}{f['ball_known_share']:>7.3f}"
              f"{f['ball_known_share_own']:>7.3f}{f['mci_within_0_1m_share']:>9.3f}"
              f"{f['mci_locked_s_max']:>9.2f}{f['mci_pos_rmse_m']:>8.3f}"
              f"{f['pf_pos_rmse_m']:>8.3f}")  # fmt: skip


def seed_range(runs: list[SeedRun]) -> str:
    return f"{runs[0].seed}-{runs[-1].seed}" if len(runs) > 1 else str(runs[0].seed)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=40.0)
    parser.add_argument("--seeds", type=int, default=16, help="seeded runs, pooled")
    parser.add_argument("--quiet", action="store_true", help="no progress on standard error")
    parser.add_argument("--first-seed", type=int, default=1, help="the seeds run from here")
    parser.add_argument("--image-seeds", type=int, default=4, help="image-mode runs beside")
    parser.add_argument("--kidnaps", type=int, default=5)
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    parser.add_argument("--perception", choices=sorted(CAMERAS), default="geometric")
    parser.add_argument("--plots", type=Path, metavar="DIR", help="write PNG figures here")
    args = parser.parse_args()
    for name in ("seeds", "jobs"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} must be at least 1")
    if args.image_seeds < 0 or args.kidnaps < 1 or not args.seconds > 4.5:
        parser.error("--image-seeds must be >= 0, --kidnaps >= 1 and --seconds > 4.5")
    if args.plots is not None:
        if importlib.util.find_spec("matplotlib") is None:
            parser.error("--plots needs matplotlib: pip install -e '.[plots]'")
        if args.plots.exists() and not args.plots.is_dir():
            parser.error(f"--plots {args.plots}: not a folder")
    noise = noise_from_perception()
    began = time.perf_counter()
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    tasks = [(seed, args.perception, args.seconds, n == 0) for n, seed in enumerate(seeds)]
    image_seeds = range(args.first_seed, args.first_seed + args.image_seeds)
    if args.perception != "image":
        tasks += [(seed, "image", args.seconds, False) for seed in image_seeds]
    compared = "geometric-fresh" if args.perception != "geometric-fresh" else "geometric"
    if args.plots is not None:  # the distributions compare the fast camera's two error models
        tasks += [(seed, compared, args.seconds, False) for seed in seeds[:4]]
    out = None if args.quiet else sys.stderr
    with (
        multiprocessing.Pool(min(args.jobs, len(tasks))) as pool,
        Progress(len(tasks), "runs", "world models", out) as progress,
    ):
        pending = pool.imap(run_seed, tasks, chunksize=1)  # in task order, as each finishes
        recovery = kidnap(args.kidnaps, 1, noise, args.perception)
        done = []
        for run in pending:
            done.append(run)
            progress.update(len(done), f"{run.camera} camera")
    main_runs = [r for r in done if r.camera == args.perception]
    image_runs = [r for r in done if r.camera == "image" and args.perception != "image"]
    pooled: dict[str, list[Any]] = {}
    singles: list[dict[int, float]] = []
    best_errors: list[float] = []
    carried: list[float] = []
    resets = 0
    ms: list[tuple[float, float]] = []
    timed: list[tuple[float, float]] = []
    for run in (seed_run.figures for seed_run in main_runs):
        for key in ("mci_pos", "mci_th", "in_box", "pf_pos", "pf_th", "team", "team_m", "avg",
                    "team_m1", "team_m2", "team_m_plain"):  # fmt: skip
            pooled.setdefault(key, []).extend(run[key])
        singles.append(run["single"])
        best_robot = min(run["single"], key=run["single"].get)  # the best robot of this run
        best_errors += run["single_errors"][best_robot]
        resets += run["resets"]
        if "mci_ms" in run:
            timed.append((run["mci_ms"], run["pf_ms"]))
        ms.append((run["mci_ms_in_match"], run["pf_ms_in_match"]))
    for seed_run in main_runs:
        carried += seed_run.carried
    r: dict[str, Any] = {**pooled, "resets": resets}
    (r["mci_ms"], r["pf_ms"]), (r["mci_ms_in_match"], r["pf_ms_in_match"]) = (
        [statistics.mean(v) for v in zip(*rows, strict=True)] for rows in (timed, ms)
    )
    best = rmse(best_errors)
    fig = {
        "mci_pos_rmse_m": rmse(r["mci_pos"]),
        "mci_heading_rmse_deg": math.degrees(rmse(r["mci_th"])),
        "mci_truth_in_box": sum(r["in_box"]) / len(r["in_box"]),
        "mci_ms_per_update": r["mci_ms"],
        "pf_pos_rmse_m": rmse(r["pf_pos"]),
        "pf_heading_rmse_deg": math.degrees(rmse(r["pf_th"])),
        "pf_ms_per_update": r["pf_ms"],
        "teamball_rmse_m": rmse(r["team"]),
        "best_single_rmse_m": best,
        "average_rmse_m": rmse(r["avg"]),
        "teamball_rmse_mirrored_m": rmse(r["team_m"]),
        "recovery_s": statistics.median(recovery),
    }
    print(f"percepts: {args.perception} mode (noise model frames={default_model().frames}), "
          f"{args.seeds} seeded runs (seeds {seeds.start}-{seeds.stop - 1}, pooled) of 4 robots "
          f"x {args.seconds:.0f} s at 30 Hz")  # fmt: skip
    print(f"{'localisation':<14}{'pos RMSE m':>12}{'head RMSE deg':>15}{'ms/update':>11}")
    print(f"{'MCI':<14}{fig['mci_pos_rmse_m']:>12.3f}{fig['mci_heading_rmse_deg']:>15.2f}"
          f"{fig['mci_ms_per_update']:>11.3f}   truth in box {fig['mci_truth_in_box']:.1%}"
          f"   resets {r['resets']}")  # fmt: skip
    print(f"{'particles':<14}{fig['pf_pos_rmse_m']:>12.3f}{fig['pf_heading_rmse_deg']:>15.2f}"
          f"{fig['pf_ms_per_update']:>11.3f}")  # fmt: skip
    print(f"  (ms/update: CPU time, best of 3 replays of robot #1's first run; wall time in the "
          f"match: MCI {r['mci_ms_in_match']:.3f}, PF {r['pf_ms_in_match']:.3f})")  # fmt: skip
    print(f"{'MCI / PF':<14}{fig['mci_pos_rmse_m'] / fig['pf_pos_rmse_m']:>12.2f}"
          f"{fig['mci_heading_rmse_deg'] / fig['pf_heading_rmse_deg']:>15.2f}"
          f"{fig['mci_ms_per_update'] / fig['pf_ms_per_update']:>11.2f}   (target: position "
          f"<= 1, ms <= 0.33)")  # fmt: skip
    print(f"team ball (every robot's own team ball; pooled over {args.seeds} seeds: "
          f"{len(r['avg'])} ticks with >= 2 robots seeing, {len(r['team'])} team balls; best "
          f"single: the best robot of each run; mirrored: each robot's messages mirrored in turn "
          f"for the whole run, the others' team balls)")  # fmt: skip
    for run_singles, seed_run in zip(singles, main_runs, strict=True):
        shown = "  ".join(f"#{i + 1} {v:.3f}" for i, v in sorted(run_singles.items()))
        print(f"  seed {seed_run.seed:>2}, single robots RMSE m: {shown}")
    for name, key in (("team ball", "teamball_rmse_m"), ("best single", "best_single_rmse_m"),
                      ("plain average", "average_rmse_m"),
                      ("team ball, one mirrored", "teamball_rmse_mirrored_m")):  # fmt: skip
        print(f"  {name:<24}{fig[key]:>8.3f} m   ratio to best single {fig[key] / best:.2f}")
    for name, key in (("  1 correct seeing", "team_m1"), ("  2+ correct seeing", "team_m2")):
        print(f"  {name:<24}{rmse(r[key]):>8.3f} m   ({len(r[key])} of the mirrored team balls)")
    plain = rmse(r["team_m_plain"])
    print(f"  {'  variance rule only':<24}{plain:>8.3f} m   (baseline: no sender distrusted; "
          f"ratio mirrored / baseline {fig['teamball_rmse_mirrored_m'] / plain:.2f}; "
          f"target mirrored <= 0.3 m)")  # fmt: skip
    print(f"  {'team ball, belief flip':<24}{rmse(carried):>8.3f} m   (instead each robot's own "
          "MCI belief mirrored once, in turn: its MCI must notice)")  # fmt: skip
    shown = ", ".join(f"{v:.2f}" for v in recovery)
    print(f"kidnap recovery s (error < 0.3 m for 1 s): {shown}; median {fig['recovery_s']:.2f}")
    pooled_summary = summary(main_runs)
    rows = [(seed_range(b), summary(b)) for b in blocks(main_runs)]
    print_summaries(
        f"the issue's figures, {args.perception} mode: team/own = team ball RMSE / own ball RMSE "
        "while the robot sees the ball; known = share of time the best ball estimate is within "
        f"{BALL_KNOWN_M} m (own: the own model alone); locked = longest MCI error > "
        f"{MCI_LOCKED_M} m while the field is seen",
        [*rows, ("pooled", pooled_summary)],
    )
    fig.update({k: v for k, v in pooled_summary.items() if k not in fig})
    fig["teamball_vs_own_ratio_block_max"] = max(f["teamball_vs_own_ratio"] for _, f in rows)
    fig["blocks"] = {name: f for name, f in rows}
    if image_runs:
        image = summary(image_runs)
        print_summaries(
            "image mode (targets: team/own <= 0.8, known >= 0.9, MCI<0.1m >= 0.9)",
            [(seed_range(image_runs), image)],
        )
        fig["image"] = image
    if args.plots is not None:
        by_mode = {args.perception: main_runs, "image": image_runs}
        by_mode[compared] = [r for r in done if r.camera == compared]
        written = write_plots(args.plots, main_runs[0], {k: v for k, v in by_mode.items() if v})
        print("plots: " + ", ".join(str(p) for p in written))
    fig["seconds"] = time.perf_counter() - began
    print(f"benchmark took {fig['seconds']:.1f} s ({args.jobs} worker processes)")
    print(json.dumps(fig))


def write_plots(folder: Path, run: SeedRun, by_mode: dict[str, list[SeedRun]]) -> list[Path]:
    """Errors over time per robot of one run (ball out of sight shaded), and the error
    distributions of every perception mode run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    tracks: list[Track] = run.figures["tracks"]
    fig, axes = plt.subplots(len(tracks), 1, figsize=(11, 2.3 * len(tracks)), sharex=True)
    series = (("MCI", "mci", "tab:blue"), ("particle filter", "pf", "tab:cyan"),
              ("own ball", "own", "tab:orange"), ("team ball", "team", "tab:red"))  # fmt: skip
    for number, (ax, track) in enumerate(zip(axes, tracks, strict=True), 1):
        t = np.arange(len(track.mci)) * DT
        unseen = ~np.array(track.sees_ball)
        ax.fill_between(t, 0, 1, where=unseen, step="mid", color="0.88", lw=0,
                        transform=ax.get_xaxis_transform(), label="ball out of sight")  # fmt: skip
        for label, key, colour in series:
            ax.plot(t, np.maximum(getattr(track, key), 1e-3), lw=0.8, color=colour, label=label)
        ax.set_yscale("log")
        ax.set_ylim(3e-3, 3.0)
        ax.set_ylabel(f"robot {number}\nerror m")
        ax.axhline(BALL_KNOWN_M, color="0.5", lw=0.6, ls=":")
    axes[0].legend(loc="upper right", ncol=5, fontsize=8, framealpha=0.9)
    axes[-1].set_xlabel("time s")
    fig.suptitle(f"world-model errors over time, {run.camera} mode, seed {run.seed} "
                 f"(dotted: {BALL_KNOWN_M} m)")  # fmt: skip
    fig.tight_layout()
    over_time = folder / f"errors_over_time_seed{run.seed}.png"
    fig.savefig(over_time, dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 4, figsize=(14, 3.6), sharey=True)
    for ax, (label, key, _) in zip(axes, series, strict=True):
        for mode, runs in by_mode.items():
            values = np.array([v for r in runs for tr in r.figures["tracks"]
                               for v in getattr(tr, key)[int(SETTLE_S / DT) + 1 :]])  # fmt: skip
            values = np.sort(values[np.isfinite(values)])
            if len(values):
                share_below = np.arange(1, len(values) + 1) / len(values)
                seeds = seed_range(runs)
                ax.plot(np.maximum(values, 1e-3), share_below, label=f"{mode} ({seeds})")
        ax.set_xscale("log")
        ax.set_xlim(3e-3, 3.0)
        ax.set_title(label)
        ax.set_xlabel("error m")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("share of ticks with a smaller error")
    axes[0].legend(fontsize=8, loc="upper left")
    fig.suptitle("error distributions per perception mode (all robots, scored ticks)")
    fig.tight_layout()
    distributions = folder / "error_distributions.png"
    fig.savefig(distributions, dpi=110)
    plt.close(fig)
    return [over_time, distributions]


if __name__ == "__main__":
    main()
