"""Supplementary-video animations (shcsnake.animate, ``shcsnake animate``)."""

from __future__ import annotations

import argparse
import shutil

import pytest

from shcsnake.animate import VIDEOS, animate, choose_output


def _is_gif(path) -> bool:
    return path.read_bytes()[:6] in (b"GIF87a", b"GIF89a")


def _parser():
    from shcsnake.cli import animate as cli

    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    return parser


def test_open_water_gif_renders(cfg, tmp_path):
    from PIL import Image

    out = animate(cfg, "open_water", tmp_path / "s1.gif", duration=1.0, fps=4,
                  progress=False)  # fmt: skip
    assert out == tmp_path / "s1.gif"
    assert _is_gif(out)
    with Image.open(out) as im:
        assert im.n_frames == 5  # t = 0, 0.25, …, 1 s
    assert [p.name for p in tmp_path.iterdir()] == ["s1.gif"]  # no temp file left


def test_mp4_without_ffmpeg_falls_back_to_gif(cfg, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None)
    path, writer, warning = choose_output(tmp_path / "s2.mp4")
    assert (path.suffix, writer) == (".gif", "pillow") and "ffmpeg" in warning
    out = animate(cfg, "channel", tmp_path / "s2.mp4", duration=0.4, fps=5,
                  progress=False)  # fmt: skip
    assert out == tmp_path / "s2.gif" and _is_gif(out)
    assert not (tmp_path / "s2.mp4").exists()
    err = capsys.readouterr().err
    assert "ffmpeg" in err and "s2.gif" in err


def test_choose_output_uses_ffmpeg_when_present(tmp_path, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: "/usr/bin/ffmpeg")
    assert choose_output(tmp_path / "v.mp4") == (tmp_path / "v.mp4", "ffmpeg", None)
    assert choose_output(tmp_path / "v.gif")[1] == "pillow"
    with pytest.raises(ValueError, match=r"\.mp4 or \.gif"):
        choose_output(tmp_path / "v.avi")


def test_cli_uneven_video(tmp_path, capsys):
    assert set(VIDEOS) == {"open_water", "channel", "uneven"}
    parser = _parser()
    out = tmp_path / "s3.gif"
    args = parser.parse_args(["animate", "uneven", "--out", str(out), "--duration",
                              "0.3", "--fps", "5", "--quiet"])  # fmt: skip
    assert args.func(args) == 0
    assert _is_gif(out)
    assert "wrote" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["open_water", "--out", "x.avi"], "--out"),
        (["open_water", "--out", "x.gif", "--duration", "-1"], "--duration"),
        (["open_water", "--out", "x.gif", "--fps", "0"], "--fps"),
        (["open_water", "--out", "x.gif", "--controllers", "nope"], "nope"),
        (["channel", "--out", "x.gif", "--channels", "c.parquet"], "--channels"),
    ],
)
def test_cli_bad_input_is_usage_error(argv, match, tmp_path, monkeypatch):
    from shcsnake.cli import UsageError

    monkeypatch.chdir(tmp_path)
    args = _parser().parse_args(["animate", *argv])
    with pytest.raises(UsageError, match=match):
        args.func(args)
