import numpy as np
import pytest

from perception.image.colors import PALETTE, SURFACE_CLASS, ColorClass
from perception.image.colortable import ColorTable, ColorTableError, build, default_table


def test_default_table_knows_the_renderer_colours():
    table = default_table()
    for name, yuv in PALETTE.items():
        assert table.classify(np.array(yuv, dtype=np.uint8)) == SURFACE_CLASS[name], name


def test_save_and_load_give_the_same_table(tmp_path):
    path = tmp_path / "field.ct"
    default_table().save(path)
    loaded = ColorTable.load(path)
    np.testing.assert_array_equal(loaded.cells, default_table().cells)


def test_empty_file_is_named(tmp_path):
    path = tmp_path / "empty.ct"
    path.write_bytes(b"")
    with pytest.raises(ColorTableError, match="empty.ct: colour table file is empty"):
        ColorTable.load(path)


@pytest.mark.parametrize(
    "damage,message",
    [
        (lambda d: b"JUNK" + d[4:], "not a colour table"),
        (lambda d: d[:-10], "corrupt colour table, payload"),
        (lambda d: d[:-1] + bytes([d[-1] ^ 0xFF]), "checksum"),
    ],
)
def test_corrupt_files_are_reported(tmp_path, damage, message):
    path = tmp_path / "bad.ct"
    default_table().save(path)
    path.write_bytes(damage(path.read_bytes()))
    with pytest.raises(ColorTableError, match=message):
        ColorTable.load(path)


def test_missing_file_is_named(tmp_path):
    with pytest.raises(ColorTableError, match="nope.ct: cannot read"):
        ColorTable.load(tmp_path / "nope.ct")


def test_build_from_labelled_images_fills_the_gaps_between_samples():
    rng = np.random.default_rng(0)
    yuv = np.zeros((2, 50, 3), dtype=np.uint8)
    yuv[0] = (100, 95, 86) + rng.integers(-3, 4, (50, 3))
    yuv[1] = (230, 128, 128) + rng.integers(-3, 4, (50, 3))
    labels = np.array([[ColorClass.GREEN] * 50, [ColorClass.WHITE] * 50], dtype=np.uint8)
    table = build([(yuv, labels)], fill_radius=2)
    assert table.classify(np.array([104, 99, 90], np.uint8)) == ColorClass.GREEN
    assert table.classify(np.array([226, 132, 124], np.uint8)) == ColorClass.WHITE
    assert table.classify(np.array([10, 250, 10], np.uint8)) == ColorClass.NONE
    with pytest.raises(ValueError, match="labels of 3 pixels"):
        build([(yuv, labels[:1, :3])])


def test_tool_builds_from_labelled_files_and_reports_bad_ones(tmp_path, capsys):
    from perception.image.colortable import main

    rng = np.random.default_rng(1)
    yuv = np.full((4, 10, 3), (100, 95, 86), np.uint8) + rng.integers(0, 3, (4, 10, 3)).astype(
        np.uint8
    )
    labels = np.full((4, 10), ColorClass.GREEN, np.uint8)
    np.savez(tmp_path / "set.npz", yuv=yuv, labels=labels)
    out = tmp_path / "t.ct"
    assert main(["build", str(out), str(tmp_path / "set.npz")]) == 0
    assert ColorTable.load(out).classify(np.array([101, 96, 87], np.uint8)) == ColorClass.GREEN
    assert main(["show", str(out)]) == 0
    assert "green" in capsys.readouterr().out
    np.savez(tmp_path / "bad.npz", yuv=yuv, labels=labels[:2])
    assert main(["build", str(out), str(tmp_path / "bad.npz")]) == 2
    assert "do not match" in capsys.readouterr().err
    (tmp_path / "empty.ct").write_bytes(b"")
    assert main(["show", str(tmp_path / "empty.ct")]) == 2


def test_pixels_classify_by_their_cell():
    table = default_table()
    rng = np.random.default_rng(2)
    yuv = rng.integers(0, 256, size=(50, 40, 3), dtype=np.uint8)
    q = yuv >> 2
    np.testing.assert_array_equal(table.classify(yuv), table.cells[q[..., 0], q[..., 1], q[..., 2]])
    assert table.classify(yuv[3, 4]) == table.classify(yuv)[3, 4]  # one pixel: a 0-d array
    # scan lines given sample-major: (R, C) flat pixel indices give classes (C, R)
    from perception.image.colortable import classes_at

    pixels = np.arange(50 * 40).reshape(40, 50)  # 40 samples of 50 lines
    np.testing.assert_array_equal(
        classes_at(table.flat, yuv.reshape(-1), pixels), table.classify(yuv).reshape(-1)[pixels].T
    )
