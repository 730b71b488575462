import math
from dataclasses import replace

import numpy as np
import pytest

from perception.camera import CameraError
from perception.fitting.evaluate import random_frame, shared_error_share
from perception.geometric.fast_camera import GeometricPerception
from perception.geometric.noise import KindErrors, NoiseModel, Persistence, default_errors
from perception.percepts import Percepts
from perception.visibility.scene import Scene
from sim2d.controller import HeadState, SensorFrame


def exact_model() -> NoiseModel:
    n = 8
    errs = default_errors(n)
    errs.detect = [1.0] * n
    errs.dist_sigma = [0.0] * n
    errs.bearing_sigma = [0.0] * n
    return NoiseModel(
        kinds={k: errs for k in ("ball", "goal", "post", "beacon", "robot")}
        | {"crossing": errs, "line_point": errs},
        line_min_width_px=0.0,
    )


def test_without_noise_percepts_are_the_truth_in_the_body_frame(frame):
    geo = GeometricPerception(noise=exact_model())
    p = geo.perceive(frame(x=-1.0, y=0.5, theta=-0.1, tilt=0.1, ball=(0.0, 0.4)))
    assert isinstance(p, Percepts)
    dx, dy = 1.0, -0.1
    c, s = math.cos(0.1), math.sin(0.1)
    bx, by = c * dx - s * dy, s * dx + c * dy
    assert math.isclose(p.ball.distance, math.hypot(bx, by), rel_tol=1e-9)
    assert math.isclose(p.ball.bearing, math.atan2(by, bx), abs_tol=1e-9)
    names = {m.name for m in p.landmarks}
    assert "yellow_goal" in names
    assert p.line_points and p.crossings


def test_seeded_runs_repeat_and_noise_is_fitted_size(frame):
    f = frame(x=-1.0, tilt=0.1, ball=(0.5, 0.0))
    a = GeometricPerception(seed=3).perceive(f)
    b = GeometricPerception(seed=3).perceive(f)
    assert a == b
    geo = GeometricPerception(seed=1)
    dists = [p.ball.distance for p in (geo.perceive(f) for _ in range(200)) if p.ball]
    assert len(dists) > 100
    assert abs(np.median(dists) - 1.5) < 0.2


def test_robots_are_seen_by_team(frame):
    geo = GeometricPerception(noise=exact_model())
    p = geo.perceive(frame(others=(("blue", 1, 1.0, 0.3), ("red", 3, 1.5, -0.4))))
    assert sorted(r.team for r in p.robots) == ["blue", "red"]


def test_bulk_line_points_equal_constructed_ones():
    from perception.percepts import LinePoint, line_points

    pts = line_points([1.0, 2.0], [3.0, -4.0])
    assert pts == [LinePoint(1.0, 3.0), LinePoint(2.0, -4.0)]
    assert hash(pts[0]) == hash(LinePoint(1.0, 3.0))


def model_with(kind: str, detect: float, bias: float, sigma: float, bearing: float) -> NoiseModel:
    """The exact model but for ``kind``, whose errors are the same in every distance bin."""
    model = exact_model()
    n = len(model.bins) - 1
    model.kinds[kind] = KindErrors([detect] * n, [bias] * n, [sigma] * n, [bearing] * n)
    return NoiseModel(kinds=model.kinds, line_min_width_px=0.6, false_rates=model.false_rates)


def truth_and_noisy(model: NoiseModel, frames: int, seed: int = 5):
    """Per frame the exact view (same grid) and the noisy percepts of the same frame."""
    rng = np.random.default_rng(seed)
    geo = GeometricPerception(noise=model, seed=seed)
    exact = GeometricPerception(noise=model, seed=seed).view  # the same scan grid
    for _ in range(frames):
        frame = random_frame(rng)
        yield exact.view(frame), geo.perceive(frame)


def test_line_points_are_kept_and_scaled_as_the_model_says():
    """With no bearing error a kept point stays on its ray: its range error is the model's."""
    model = model_with("line_point", detect=0.7, bias=0.02, sigma=0.05, bearing=0.0)
    true_points = kept = 0
    errors = []
    for view, p in truth_and_noisy(model, 150):
        true_points += len(view.line_x)
        kept += len(p.line_points)
        rays = {
            round(math.atan2(y, x), 9): math.hypot(x, y)
            for x, y in zip(view.line_x, view.line_y, strict=True)
        }
        for q in p.line_points:
            errors.append(math.hypot(q.x, q.y) / rays[round(math.atan2(q.y, q.x), 9)] - 1)
    assert true_points > 4000
    assert abs(kept / true_points - 0.7) < 0.02
    assert abs(np.mean(errors) - 0.02) < 0.003
    assert abs(np.std(errors) - 0.05) < 0.003


@pytest.mark.parametrize("shared", [0.0, 0.6])
def test_the_points_of_one_line_share_the_models_part_of_their_error(shared):
    """Within a frame, the points of one field line err together by ``line_point_shared``
    of their variance (the image mode finds a line's points on the same edges); across
    lines and frames the spread stays the model's."""
    model = model_with("line_point", detect=0.9, bias=0.0, sigma=0.05, bearing=0.0)
    model.line_point_shared = shared
    rng = np.random.default_rng(3)
    geo = GeometricPerception(noise=model, seed=3)
    exact = GeometricPerception(noise=model, seed=3).view
    per_frame, errors = [], []
    for _ in range(200):
        frame = random_frame(rng)
        n = exact.look_at(frame).points
        x, y, line = exact.points[:, :n]
        truth = {
            round(math.atan2(b, a), 9): (math.hypot(a, b), k)
            for a, b, k in zip(x, y, line, strict=True)
        }
        z, lines = [], []
        for q in geo.perceive(frame).line_points:
            d, k = truth[round(math.atan2(q.y, q.x), 9)]
            z.append((math.hypot(q.x, q.y) / d - 1) / 0.05)
            lines.append(k)
        per_frame.append((np.array(z), np.array(lines)))
        errors += z
    assert len(errors) > 4000
    assert abs(shared_error_share(per_frame) - shared) < 0.06
    assert abs(np.std(errors) - 1.0) < 0.08


def _ball_error_pairs(model: NoiseModel, turn: float) -> np.ndarray:
    """The ball's relative distance errors in two frames of one robot whose camera turned
    by ``turn`` rad between them (a new camera for each of 1500 robots)."""
    rng, pairs = np.random.default_rng(8), []
    for i in range(1500):
        first = random_frame(rng)
        while Scene(first).ball_view() is None:
            first = random_frame(rng)
        head = replace(first.head, pan=first.head.pan + turn)
        second = replace(first, time=first.time + 0.1, head=head)
        camera, errors = GeometricPerception(noise=model, seed=i, lasting_errors=True), []
        for frame in (first, second):
            ball, true = camera.perceive(frame).ball, Scene(frame).ball_view()
            errors.append(
                np.nan if ball is None or true is None else ball.distance / true.distance - 1
            )
        pairs.append(errors)
    pairs = np.array(pairs)
    return pairs[~np.isnan(pairs).any(axis=1)]


def test_errors_are_remembered_while_the_view_changes_little():
    """A slow share of an object's error is kept between frames, forgotten as the camera
    turns (``Persistence``); without it every frame draws afresh."""
    model = model_with("ball", detect=1.0, bias=0.0, sigma=0.05, bearing=0.0)
    model.object_persistence = Persistence(slow=0.8, view_change=0.2)
    same = np.corrcoef(_ball_error_pairs(model, 0.0).T)[0, 1]
    turned = np.corrcoef(_ball_error_pairs(model, 0.2).T)[0, 1]
    assert abs(same - 0.8) < 0.06
    assert abs(turned - 0.8 * math.exp(-1.0)) < 0.08
    model.object_persistence = Persistence()
    assert abs(np.corrcoef(_ball_error_pairs(model, 0.0).T)[0, 1]) < 0.07


def test_ball_misses_and_bearing_errors_follow_the_model():
    model = model_with("ball", detect=0.8, bias=0.0, sigma=0.0, bearing=0.05)
    visible = found = 0
    bearing_errors = []
    for view, p in truth_and_noisy(model, 600):
        balls = [o for o in view.objects if o.kind == "ball"]
        visible += len(balls)
        if p.ball is not None:
            found += 1
            (ball,) = balls
            assert math.isclose(p.ball.distance, math.hypot(ball.x, ball.y), rel_tol=1e-9)
            error = p.ball.bearing - math.atan2(ball.y, ball.x)
            bearing_errors.append((error + math.pi) % (2 * math.pi) - math.pi)
    assert visible > 300
    assert abs(found / visible - 0.8) < 0.05
    assert abs(np.std(bearing_errors) - 0.05) < 0.006
    assert abs(np.mean(bearing_errors)) < 0.006


def test_spurious_crossings_come_at_the_models_rate():
    model = model_with("crossing", detect=0.0, bias=0.0, sigma=0.0, bearing=0.0)
    model.false_rates = {"crossing": 0.5}
    # about a thousand frames with line points: the bounds are 3.5 standard errors and more
    counts = [len(p.crossings) for view, p in truth_and_noisy(model, 1500) if p.line_points]
    assert len(counts) > 1000
    assert abs(np.mean(counts) - 0.5) < 0.08
    assert abs(np.var(counts) - 0.5) < 0.12  # Poisson: variance as the mean


@pytest.mark.parametrize(
    "kwargs, field", [({"scan_step": 0}, "scan_step"), ({"row_step": 0}, "row_step")]
)
def test_impossible_scan_spacing_is_named(kwargs, field):
    with pytest.raises(ValueError, match=field):
        GeometricPerception(**kwargs)


def test_small_turns_agree_with_the_library():
    from perception.geometric.errors import turn

    for angle in np.linspace(-0.5, 0.5, 2001):
        c, s = turn(float(angle))
        assert abs(c - math.cos(angle)) < 1e-14 and abs(s - math.sin(angle)) < 1e-14


def test_the_noise_kinds_are_the_models():
    from perception.geometric.errors import CROSSING_KIND, LINE_POINT_KIND, ROBOT_KIND
    from perception.geometric.noise import KINDS

    assert (KINDS[ROBOT_KIND], KINDS[CROSSING_KIND], KINDS[LINE_POINT_KIND]) == (
        "robot",
        "crossing",
        "line_point",
    )


def test_a_crowded_frame_gives_the_percepts_of_a_perceiver_made_for_it(frame):
    # 24 robots in a row ahead: more than the output array first holds
    others = tuple(
        ("blue" if i % 2 else "red", i, 0.4 + 0.15 * i, 0.3 - 0.05 * i) for i in range(24)
    )
    crowded, clear = frame(x=-2.0, others=others), frame(x=-2.0)
    growing, grown = GeometricPerception(seed=5), GeometricPerception(seed=5)
    grown._grow(30)
    for f in (clear, crowded, clear):
        p = growing.perceive(f)
        assert p == grown.perceive(f)
    assert p.line_points and growing.perceive(crowded).robots


def test_an_impossible_camera_is_named_and_draws_no_noise(frame):
    good = frame(x=-1.0, tilt=0.1)
    bad = SensorFrame(good.time, good.pose, HeadState(0.0, 0.1, -0.2), good.ball, good.robots)
    geo = GeometricPerception(seed=4)
    with pytest.raises(CameraError, match="camera_height"):
        geo.perceive(bad)
    assert geo.perceive(good) == GeometricPerception(seed=4).perceive(good)
