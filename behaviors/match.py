"""Matches between two behaviour folders, and tournaments of seeded matches.

    report = run_match(MatchSpec(home="behaviors/soccer", away="my_team", seed=3))
    print(format_report(report))

The home team plays red (and kicks off first), the away team blue. Specs and reports are plain
data (picklable and JSON-ready) so that matches can run in other processes or on other machines:
tournaments of seeded matches are :mod:`behaviors.tournament`'s.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any, TextIO

from behaviors.agent import LAYERS, AgentOptions, SoccerAgent
from behaviors.build import DEFAULT_BEHAVIOR, Behavior, BehaviorError, load_behavior
from behaviors.cooperation import SharedDecodings
from behaviors.platform_check import platform_problems
from behaviors.progress import Progress
from behaviors.recording import BehaviourRecorder, branch_table
from behaviors.sources import branch_sources
from behaviors.stats import StatsRecorder, TeamStats
from runtime import RuntimeEngineError
from runtime.errors import MissingRegistrations
from sim2d.config import MatchConfig, RadioConfig, RulesConfig
from sim2d.log import MatchLog, parse_log, read_log
from sim2d.match import Match
from sim2d.outputs import LOG_EXTENSIONS, VIDEO_EXTENSIONS, check_output
from sim2d.render import check_video_path, render_log

PROGRESS_EVERY = 1.0  # s of simulated time between progress updates


@dataclass(frozen=True)
class MatchSpec:
    """Everything that decides a match; the same spec gives the same match."""

    home: str = str(DEFAULT_BEHAVIOR)
    away: str = str(DEFAULT_BEHAVIOR)
    seed: int = 0
    duration: float = 600.0  # s of PLAYING time in all, split over the halves
    halves: int = 2
    perception: str = "geometric"
    radio_loss: float = 0.0
    acoustic: bool = True
    cognition_hz: float = 10.0  # perception, world models and behaviour (motion: every tick)
    video: str | None = None
    log: str | None = None  # .jsonl or .jsonl.gz, streamed while the match is played
    behaviour_log: bool = True  # with a log: every robot's behaviour records in it
    video_every: int = 1  # draw every n-th log frame (the log holds 10 frames per second)
    rules: tuple[
        tuple[str, Any], ...
    ] = ()  # further RulesConfig settings, e.g. (("set_duration", 1.0),)

    def config(self) -> MatchConfig:
        rules = RulesConfig(
            halves=self.halves, half_duration=self.duration / self.halves, **dict(self.rules)
        )
        return MatchConfig(rules=rules, radio=RadioConfig(loss=self.radio_loss))


@dataclass
class MatchReport:
    spec: MatchSpec
    teams: dict[str, str]  # colour -> behaviour name
    score: dict[str, int]
    stats: dict[str, TeamStats]
    simulated: float  # s
    wall: float  # s
    cpu: float  # s of this process
    profile: dict[str, float] = field(default_factory=dict)  # s per layer: agents CPU, sim wall
    controller_errors: dict[str, int] = field(default_factory=dict)
    lost_frames: int = 0  # camera frames perception failed on (all robots)
    camera_frames: int = 0  # camera frames of all robots (one a cognition cycle)

    @property
    def realtime(self) -> float:
        """Simulated seconds per second of this process's CPU time (one core)."""
        return self.simulated / self.cpu if self.cpu > 0 else math.inf

    def goal_difference(self, team: str = "red") -> int:
        other = next(t for t in self.score if t != team)
        return self.score[team] - self.score[other]

    def to_dict(self) -> dict[str, Any]:
        return {
            "spec": dataclasses.asdict(self.spec),
            "teams": self.teams,
            "score": self.score,
            "stats": {t: s.to_dict() for t, s in self.stats.items()},
            "simulated": self.simulated,
            "wall": self.wall,
            "cpu": self.cpu,
            "realtime": self.realtime,
            "profile": self.profile,
            "controller_errors": self.controller_errors,
            "lost_frames": self.lost_frames,
            "camera_frames": self.camera_frames,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MatchReport:
        """The report :meth:`to_dict` gave (raises KeyError or TypeError on other data)."""
        spec = dict(data["spec"])
        spec["rules"] = tuple((str(k), v) for k, v in spec["rules"])
        return cls(
            spec=MatchSpec(**spec),
            teams=dict(data["teams"]),
            score={team: int(goals) for team, goals in data["score"].items()},
            stats={team: TeamStats(**stats) for team, stats in data["stats"].items()},
            simulated=float(data["simulated"]),
            wall=float(data["wall"]),
            cpu=float(data["cpu"]),
            profile=dict(data["profile"]),
            controller_errors=dict(data["controller_errors"]),
            lost_frames=int(data["lost_frames"]),
            camera_frames=int(data.get("camera_frames", 0)),
        )


@dataclass(frozen=True)
class MatchFailure:
    """A tournament's match that raised or lost its worker on every attempt."""

    spec: MatchSpec
    error: str  # the last attempt's, in one line
    attempts: int


def build_agents(
    config: MatchConfig,
    behaviors: dict[str, Behavior],
    seed: int,
    options: AgentOptions,
    record: bool = False,
) -> dict[str, SoccerAgent]:
    """One agent per robot; ``behaviors`` maps team colours to compiled behaviours.

    With ``record`` every agent writes behaviour records (:mod:`behaviors.recording`)."""
    agents = {}
    shared = SharedDecodings()  # the match's cache of decoded cooperative messages
    for t, team in enumerate(config.teams):
        branches = None
        for number in range(1, config.robots_per_team + 1):
            agent_seed = seed * 1000 + 100 * t + number
            try:
                agents[f"{team}{number}"] = SoccerAgent(
                    behaviors[team].code,
                    team,
                    number,
                    config,
                    options,
                    seed=agent_seed,
                    match_seed=seed,
                    shared=shared,
                )
            except MissingRegistrations as exc:  # symbols the soccer platform does not offer
                raise BehaviorError(platform_problems(exc, behaviors[team].agents_file)) from None
            except RuntimeEngineError as exc:
                where = behaviors[team].agents_file
                raise BehaviorError(f"{where}: cannot run on the soccer platform: {exc}") from None
            if record:
                agent = agents[f"{team}{number}"]
                if branches is None:  # one table a team: the robots share the code
                    branches = branch_table(agent.engine, branch_sources(behaviors[team]))
                agent.recorder = BehaviourRecorder(agent.engine, behaviors[team].name, branches)
    return agents


def run_match(spec: MatchSpec, out: TextIO | None = None) -> MatchReport:
    """Play one match, showing its progress on ``out`` (none by default).

    Raises ``BehaviorError`` (compile errors) and ``ConfigError`` (output paths) before
    kick-off."""
    if spec.log is not None:  # checked before kick-off: a bad path must not cost the match
        check_output(spec.log, "log", LOG_EXTENSIONS)
    if spec.video is not None:
        check_output(spec.video, "video", VIDEO_EXTENSIONS)
        check_video_path(spec.video)  # and PyAV for MP4
    home, away = load_behavior(spec.home), load_behavior(spec.away)
    config = spec.config()
    red, blue = config.teams
    options = AgentOptions(
        perception=spec.perception,
        acoustic=spec.acoustic,
        cognition_hz=spec.cognition_hz,
        overlay=spec.video is not None or spec.log is not None,
    )
    record = spec.log is not None and spec.behaviour_log
    agents = build_agents(config, {red: home, blue: away}, spec.seed, options, record)
    log = MatchLog(spec.log) if spec.log is not None else MatchLog()  # checked before kick-off
    match = Match(config, spec.seed, agents, log, {red: home.name, blue: away.name})
    recorder = StatsRecorder(match, agents)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    last_report = 0.0
    half = config.rules.half_duration
    try:
        with Progress(spec.duration, "s played", "match", out) as progress:
            while not match.finished:
                match.step()
                recorder.tick()
                if out is not None and match.time - last_report >= PROGRESS_EVERY:
                    last_report = match.time
                    played = (match.game.half - 1) * half + match.game.half_played
                    progress.update(played, f"{match.time:.0f} s simulated")
            progress.update(spec.duration, f"{match.time:.0f} s simulated")
        result = match.result()
        match.close()
    except BaseException:
        log.discard()  # no half-written log
        raise
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    profile = {layer: sum(a.profile[layer] for a in agents.values()) for layer in LAYERS}
    profile["physics"] = result.profile.get("physics", 0.0) + result.profile.get("rules", 0.0)
    profile["log"] = result.profile.get("log", 0.0)
    profile["camera"] = sum(a.camera_seconds for a in agents.values())  # part of perception
    if spec.video is not None:
        logged = read_log(spec.log) if spec.log else parse_log(log.text(), "<match>")
        render_log(logged, spec.video, None, spec.video_every)
    return MatchReport(
        spec=spec,
        teams={red: home.name, blue: away.name},
        score=dict(result.score),
        stats=recorder.result(result.score),
        simulated=result.time,
        wall=wall,
        cpu=cpu,
        profile=profile,
        controller_errors=dict(result.controller_errors),
        lost_frames=sum(a.lost_frames for a in agents.values()),
        camera_frames=sum(a.cycles for a in agents.values()),
    )


# -- text -----------------------------------------------------------------------------------


def format_report(report: MatchReport) -> str:
    """The score and a statistics table, as ``python -m behaviors match`` prints them."""
    teams = list(report.score)
    a, b = teams
    lines = [
        f"{a} ({report.teams[a]}) {report.score[a]} : {report.score[b]} ({report.teams[b]}) {b}",
        f"{report.simulated:.0f} s simulated in {report.wall:.1f} s "
        f"({report.realtime:.1f}x real time on one core), seed {report.spec.seed}, "
        f"{report.spec.perception} perception, radio loss {report.spec.radio_loss:.0%}",
        "",
        f"{'':24}{a:>10}{b:>10}",
    ]
    sa, sb = report.stats[a], report.stats[b]
    rows: list[tuple[str, str, str]] = [
        ("goals", str(sa.goals), str(sb.goals)),
        ("possession", f"{sa.possession:.0%}", f"{sb.possession:.0%}"),
        ("shots", str(sa.shots), str(sb.shots)),
        ("passes completed", str(sa.passes), str(sb.passes)),
        (
            "localisation error",
            f"{sa.localization_error * 100:.0f} cm",
            f"{sb.localization_error * 100:.0f} cm",
        ),
        ("2+ going for the ball", f"{sa.crowding_share:.1%}", f"{sb.crowding_share:.1%}"),
    ]
    lines += [f"{name:24}{x:>10}{y:>10}" for name, x, y in rows]
    total = sum(report.profile.get(k, 0.0) for k in (*LAYERS, "physics")) or 1e-9
    split = ", ".join(
        f"{k} {100 * report.profile.get(k, 0.0) / total:.0f}%" for k in ("physics", *LAYERS)
    )
    lines += ["", f"time by layer: {split}"]
    if report.controller_errors:
        lines.append(f"controller errors: {report.controller_errors}")
    if report.lost_frames:
        lines.append(f"camera frames lost to perception errors: {report.lost_frames}")
    return "\n".join(lines)


def format_tournament(results: Iterable[MatchReport | MatchFailure]) -> str:
    """One row per match (a failed one: its error) and the home team's record."""
    results = list(results)
    reports = [r for r in results if isinstance(r, MatchReport)]
    header = (
        f"{'seed':>5} {'score':>7} {'poss':>6} {'shots':>7} {'passes':>7} {'loc cm':>8} "
        f"{'2+ at ball':>14}"
    )
    lines = [header]
    wins = draws = losses = gd = 0
    for r in results:
        if isinstance(r, MatchFailure):
            tries = f" ({_count(r.attempts, 'attempt')})" if r.attempts > 1 else ""
            lines.append(f"{r.spec.seed:>5}   error{tries}: {r.error}")
            continue
        red, blue = list(r.score)
        s, t = r.stats[red], r.stats[blue]
        diff = r.goal_difference(red)
        gd += diff
        wins, draws, losses = wins + (diff > 0), draws + (diff == 0), losses + (diff < 0)
        lines.append(
            f"{r.spec.seed:>5} {r.score[red]:>3}:{r.score[blue]:<3} {s.possession:>6.0%} "
            f"{s.shots:>3}/{t.shots:<3} {s.passes:>3}/{t.passes:<3} "
            f"{100 * s.localization_error:>3.0f}/{100 * t.localization_error:<4.0f}"
            f"{s.crowding_share:>7.1%}/{t.crowding_share:<6.1%}"
        )
    failed = len(results) - len(reports)
    if failed and not reports:
        lines += ["", f"{_count(failed, 'match')}, all failed"]
    if reports:
        names = reports[0].teams
        red, blue = list(reports[0].score)
        lines += [
            "",
            f"home ({names[red]}, red) against away ({names[blue]}, blue): "
            f"{_count(wins, 'win')}, {_count(draws, 'draw')}, {_count(losses, 'loss')}, "
            f"goal difference {gd:+d}" + (f"; {_count(failed, 'match')} failed" if failed else ""),
            "columns: home/away; poss = home possession; 2+ at ball = share of the time two or "
            "more robots of a team went for the ball at once",
        ]
    return "\n".join(lines)


def _count(number: int, noun: str) -> str:
    """``1 win``, ``2 wins``, ``1 loss``, ``0 losses``."""
    if number == 1:
        return f"1 {noun}"
    return f"{number} {noun}{'es' if noun.endswith(('s', 'ch')) else 's'}"
