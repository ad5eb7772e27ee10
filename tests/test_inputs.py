"""io.read_input_text: the one reader of small named text inputs (config, weights)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from shcsnake.config import ConfigError, read_yaml
from shcsnake.io import read_input_text
from shcsnake.weights import MAX_WEIGHTS_BYTES, WeightsError, read_weights


class BadInput(Exception):
    pass


def _read(p: Path, limit: int = 100) -> str:
    return read_input_text(
        p,
        what="thing file",
        limit=limit,
        error=BadInput,
        too_big=lambda size: f"{size} bytes; at most {limit}",
        missing=lambda p: LookupError(f"no thing at {p}"),
    )


def test_reads_utf8_text(tmp_path):
    p = tmp_path / "a.txt"
    p.write_text("λ = 1\n", encoding="utf-8")
    assert _read(p) == "λ = 1\n"


def test_exactly_at_the_limit_is_read(tmp_path):
    p = tmp_path / "a.txt"
    p.write_bytes(b"x" * 100)
    assert _read(p) == "x" * 100


def test_over_the_limit_refused_with_size(tmp_path):
    p = tmp_path / "a.txt"
    p.write_bytes(b"x" * 101)
    with pytest.raises(
        BadInput, match=r"thing file .*a\.txt is 101 bytes; at most 100"
    ):
        _read(p)


def test_missing_raises_the_callers_exception(tmp_path):
    with pytest.raises(LookupError, match="no thing at .*nope"):
        _read(tmp_path / "nope")


def test_directory_refused(tmp_path):
    with pytest.raises(BadInput, match="is a directory"):
        _read(tmp_path)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_fifo_refused_without_blocking(tmp_path):
    p = tmp_path / "fifo"
    os.mkfifo(p)
    with pytest.raises(BadInput, match="not a regular file"):
        _read(p)


def test_not_utf8_refused(tmp_path):
    p = tmp_path / "a.bin"
    p.write_bytes(b"\xff\xfe\x00bad")
    with pytest.raises(BadInput, match=r"thing file .* is not text \(UTF-8\)"):
        _read(p)


def test_unreadable_names_the_file(tmp_path, monkeypatch):
    # A read that fails with an OSError (here EACCES, as for a mode-000 file read by
    # a non-root user) is the caller's error naming the file. The failure is injected
    # rather than made with chmod, so the test runs as root too (root reads mode 000).
    p = tmp_path / "a.txt"
    p.write_text("x")
    real = Path.read_text

    def refuse(self, *args, **kwargs):
        if self == p:
            raise PermissionError(13, "Permission denied", str(self))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Path, "read_text", refuse)
    with pytest.raises(
        BadInput, match=r"cannot read thing file .*a\.txt: Permission denied"
    ):
        _read(p)


def test_config_reader_uses_it(tmp_path):
    with pytest.raises(ConfigError, match="config file not found"):
        read_yaml(tmp_path / "missing.yaml")
    p = tmp_path / "bin.yaml"
    p.write_bytes(b"\xff\xfe")
    with pytest.raises(ConfigError, match="config file .* is not text"):
        read_yaml(p)


def test_weights_reader_uses_it(tmp_path):
    with pytest.raises(FileNotFoundError, match="run `shcsnake learn --out"):
        read_weights(tmp_path / "weights.json")
    p = tmp_path / "weights.json"
    p.write_bytes(b" " * (MAX_WEIGHTS_BYTES + 1))
    with pytest.raises(
        WeightsError, match=r"is 100,001 bytes; a weights file is at most"
    ):
        read_weights(p)
    with pytest.raises(WeightsError, match="learned weights file .* is a directory"):
        read_weights(tmp_path)
