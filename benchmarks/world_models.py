"""World-model figures on seeded runs: MCI vs particle localisation, team ball, kidnap recovery.

Percepts come from ``perception.geometric`` (the fast camera mode with its fitted noise model;
``--perception image`` renders the images and runs the vision instead; ``geometric-lasting``
keeps a slow share of the errors from frame to frame, as the image mode's errors last) on
true poses of robots walking to random waypoints with noisy odometry; the world models'
expected noise is read from the same noise model. Prints a table, then one JSON line.

    .venv/bin/python benchmarks/world_models.py [--seconds 40] [--seeds 4] [--first-seed 1]
        [--kidnaps 5] [--perception geometric|geometric-lasting|image]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path

# this folder holds scripts named like the packages (perception.py): import the packages
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import numpy as np  # noqa: E402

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
    "geometric": GeometricPerception,
    "geometric-lasting": partial(GeometricPerception, lasting_errors=True),  # errors that last
    "image": ImagePerception,
}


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=40.0)
    parser.add_argument("--seeds", type=int, default=4, help="seeded runs, pooled")
    parser.add_argument("--first-seed", type=int, default=1, help="the seeds run from here")
    parser.add_argument("--kidnaps", type=int, default=5)
    parser.add_argument("--perception", choices=sorted(CAMERAS), default="geometric")
    args = parser.parse_args()
    noise = noise_from_perception()
    began = time.perf_counter()
    pooled: dict[str, list] = {}
    singles, best_errors, carried, resets, ms, timed = [], [], [], 0, [], []
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    for seed in seeds:
        rec = record(args.seconds, seed, camera=args.perception)
        run = match(rec, noise, timed=not timed)
        for key in ("mci_pos", "mci_th", "in_box", "pf_pos", "pf_th", "team", "team_m", "avg",
                    "team_m1", "team_m2", "team_m_plain"):  # fmt: skip
            pooled.setdefault(key, []).extend(run[key])
        singles.append(run["single"])
        best_robot = min(run["single"], key=run["single"].get)  # the best robot of this run
        best_errors += run["single_errors"][best_robot]
        carried += mirrored_beliefs(rec, noise, window=args.seconds / 4.5)
        resets += run["resets"]
        if "mci_ms" in run:
            timed.append((run["mci_ms"], run["pf_ms"]))
        ms.append((run["mci_ms_in_match"], run["pf_ms_in_match"]))
    recovery = kidnap(args.kidnaps, 1, noise, args.perception)
    r = {**pooled, "resets": resets}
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
          f"{fig['mci_ms_per_update'] / fig['pf_ms_per_update']:>11.2f}")  # fmt: skip
    print(f"team ball (every robot's own team ball; pooled over {args.seeds} seeds: "
          f"{len(r['avg'])} ticks with >= 2 robots seeing, {len(r['team'])} team balls; best "
          f"single: the best robot of each run; mirrored: each robot's messages mirrored in turn "
          f"for the whole run, the others' team balls)")  # fmt: skip
    for n, run_singles in enumerate(singles, 1):
        shown = "  ".join(f"#{i + 1} {v:.3f}" for i, v in sorted(run_singles.items()))
        print(f"  run {n}, single robots RMSE m: {shown}")
    for name, key in (("team ball", "teamball_rmse_m"), ("best single", "best_single_rmse_m"),
                      ("plain average", "average_rmse_m"),
                      ("team ball, one mirrored", "teamball_rmse_mirrored_m")):  # fmt: skip
        print(f"  {name:<24}{fig[key]:>8.3f} m   ratio to best single {fig[key] / best:.2f}")
    for name, key in (("  1 correct seeing", "team_m1"), ("  2+ correct seeing", "team_m2")):
        print(f"  {name:<24}{rmse(r[key]):>8.3f} m   ({len(r[key])} of the mirrored team balls)")
    plain = rmse(r["team_m_plain"])
    print(f"  {'  variance rule only':<24}{plain:>8.3f} m   (baseline: no sender distrusted; "
          f"ratio mirrored / baseline {fig['teamball_rmse_mirrored_m'] / plain:.2f})")  # fmt: skip
    print(f"  {'team ball, belief flip':<24}{rmse(carried):>8.3f} m   (instead each robot's own "
          "MCI belief mirrored once, in turn: its MCI must notice)")  # fmt: skip
    shown = ", ".join(f"{v:.2f}" for v in recovery)
    print(f"kidnap recovery s (error < 0.3 m for 1 s): {shown}; median {fig['recovery_s']:.2f}")
    print(f"benchmark took {time.perf_counter() - began:.1f} s")
    print(json.dumps(fig))


if __name__ == "__main__":
    main()
