import json

import numpy as np
import pytest

from perception.fitting.evaluate import compare, random_frame
from perception.fitting.fit_noise import main as fit_main
from perception.geometric.fast_camera import GeometricPerception
from perception.geometric.noise import (
    KINDS,
    NoiseModel,
    NoiseModelError,
    Persistence,
    default_model,
)
from perception.visibility.scene import Scene


def test_shipped_model_is_fitted_and_covers_every_kind():
    model = default_model()
    assert model.frames >= 1000
    assert set(model.kinds) == set(KINDS)
    ball = model.kinds["ball"]
    assert 0.0 < min(ball.detect) <= max(ball.detect) <= 1.0
    assert all(s > 0 for s in ball.dist_sigma)


def test_save_and_load_round_trip(tmp_path):
    path = tmp_path / "model.json"
    default_model().save(path)
    loaded = NoiseModel.load(path)
    assert loaded.kinds == default_model().kinds and loaded.bins == default_model().bins


@pytest.mark.parametrize(
    "text,word",
    [
        ("", "not a noise model"),
        ("{}", "not a noise model"),
        ('{"bins": [0, 1], "kinds": {}}', None),
    ],
)
def test_bad_model_files_are_named(tmp_path, text, word):
    path = tmp_path / "bad.json"
    path.write_text(text)
    if word is None:  # a minimal model is fine: missing kinds take defaults
        assert NoiseModel.load(path).bins == [0.0, 1.0]
        return
    with pytest.raises(NoiseModelError, match=f"bad.json: {word}"):
        NoiseModel.load(path)


def test_the_shared_share_of_line_point_errors_is_kept_and_checked(tmp_path):
    assert 0.3 < default_model().line_point_shared < 0.9  # fitted from the image mode
    path = tmp_path / "model.json"
    default_model().save(path)
    assert NoiseModel.load(path).line_point_shared == default_model().line_point_shared
    for share in (-0.1, 1.0, float("nan")):
        with pytest.raises(NoiseModelError, match="line_point_shared"):
            NoiseModel(line_point_shared=share)


def test_how_errors_last_is_fitted_kept_and_checked(tmp_path):
    model = default_model()
    for kept in (model.object_persistence, model.line_persistence):
        assert 0.3 < kept.slow < 1.0 and 0.05 < kept.view_change < 2.0  # fitted
    path = tmp_path / "model.json"
    model.save(path)
    loaded = NoiseModel.load(path)
    assert loaded.object_persistence == model.object_persistence
    assert loaded.line_persistence == model.line_persistence
    with pytest.raises(NoiseModelError, match="persistence.objects.slow"):
        NoiseModel(object_persistence=Persistence(slow=1.0))
    with pytest.raises(NoiseModelError, match="persistence.lines.view_change"):
        NoiseModel(line_persistence=Persistence(view_change=-1.0))


def test_inconsistent_bins_are_rejected():
    with pytest.raises(NoiseModelError, match="increasing"):
        NoiseModel(bins=[0.0, 2.0, 1.0])
    data = json.loads(default_model().to_json())
    data["kinds"]["ball"]["detect"] = [1.0]
    with pytest.raises(NoiseModelError, match="ball.detect has 1 values"):
        NoiseModel(
            bins=data["bins"],
            kinds={"ball": type(default_model().kinds["ball"])(**data["kinds"]["ball"])},
        )


def test_fit_tool_writes_a_loadable_model(tmp_path, capsys):
    out = tmp_path / "fit.json"
    assert fit_main(["--frames", "12", "--out", str(out)]) == 0
    assert NoiseModel.load(out).frames == 12
    assert "written to" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        fit_main(["--frames", "3", "--out", str(out)])


def test_geometric_errors_resemble_the_image_modes_for_the_ball():
    rng = np.random.default_rng(4)
    geo = GeometricPerception(seed=4)
    errors = []
    for _ in range(150):
        frame = random_frame(rng)
        errors += [o.rel_error for o in compare(Scene(frame), geo.perceive(frame))
                   if o.kind == "ball" and o.found and o.distance < 3]  # fmt: skip
    assert len(errors) > 30
    fitted = default_model().kinds["ball"]
    assert abs(np.median(errors) - np.median(fitted.dist_bias[:6])) < 0.02
