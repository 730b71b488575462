"""Output paths are checked before a run: extension, folder, permissions."""

from __future__ import annotations

from pathlib import Path

import pytest

from sim2d.__main__ import main
from sim2d.config import ConfigError
from sim2d.outputs import LOG_EXTENSIONS, VIDEO_EXTENSIONS, check_output


@pytest.mark.parametrize("name", ["m.jsonl", "m.JSONL", "m.jsonl.gz"])
def test_known_log_names_pass(tmp_path: Path, name: str) -> None:
    assert check_output(tmp_path / name, "--log", LOG_EXTENSIONS) == tmp_path / name


@pytest.mark.parametrize("name", ["m.json", "m.gz", "m.avi", "m"])
def test_unknown_extensions_name_the_option_and_the_known_ones(tmp_path: Path, name: str) -> None:
    with pytest.raises(ConfigError, match=r"^--video: .*\.mp4 or \.gif"):
        check_output(tmp_path / name, "--video", VIDEO_EXTENSIONS)


def test_a_folder_is_not_an_output_file(tmp_path: Path) -> None:
    folder = tmp_path / "x.mp4"
    folder.mkdir()
    with pytest.raises(ConfigError, match="is a folder"):
        check_output(folder, "--video", VIDEO_EXTENSIONS)


def test_a_file_in_place_of_the_folder_is_refused(tmp_path: Path) -> None:
    (tmp_path / "f").write_text("")
    with pytest.raises(ConfigError, match="is not a folder"):
        check_output(tmp_path / "f" / "m.jsonl", "--log", LOG_EXTENSIONS)


def test_sim2d_refuses_a_negative_duration(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--duration", "-5"]) == 2
    assert capsys.readouterr().err.strip() == "error: --duration: -5.0 must be positive"


def test_sim2d_checks_the_video_before_playing(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--duration", "600", "--video", "x.avi"]) == 2
    captured = capsys.readouterr()
    assert captured.err.startswith("error: --video: ") and captured.out == ""
