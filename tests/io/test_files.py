"""Bounded reading (easement.io.files): regular files only, a bounded size, never a blocked open.

References: the kinds of file are made by the operating system itself (``os.mkfifo``, a link to
``/dev/zero``, a socket bound by ``socket``); sizes are counted with ``len``; memory is measured
with ``tracemalloc``.  Every reader and the spec reader are checked to go through it.
"""

import dataclasses
import json
import os
import socket
import sys
import threading
import tracemalloc

import pytest

from easement.errors import EasementError, FormatError, SpecError
from easement.io.files import over_limit, read_bytes
from easement.io.mapping import read_mapping
from easement.limits import LIMITS

posix_only = pytest.mark.skipif(not hasattr(os, "mkfifo") or not os.path.exists("/dev/zero"),
                                reason="FIFOs and /dev/zero are POSIX")


@pytest.fixture
def fifo(tmp_path):
    """Make a FIFO; a watchdog opens it for writing after 15 s, so that a reader that blocks fails, not hangs."""
    timers = []

    def make(name):
        path = tmp_path / name
        os.mkfifo(path)

        def unblock():
            try:
                os.close(os.open(path, os.O_WRONLY | os.O_NONBLOCK))
            except OSError:  # ENXIO: nobody is waiting to read it
                pass

        timer = threading.Timer(15.0, unblock)
        timer.daemon = True
        timer.start()
        timers.append(timer)
        return path

    yield make
    for timer in timers:
        timer.cancel()


@pytest.fixture
def zero_link(tmp_path):
    def make(name):
        path = tmp_path / name
        path.symlink_to("/dev/zero")
        return path
    return make


def peak_bytes(function, *args, **kwargs):
    """(exception raised or None, peak bytes Python allocated while calling)."""
    tracemalloc.start()
    try:
        function(*args, **kwargs)
        caught = None
    except EasementError as error:
        caught = error
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    return caught, peak


# --------------------------------------------------------------- read_bytes
def test_a_regular_file_is_read_whole(tmp_path):
    path = tmp_path / "a.bin"
    data = bytes(range(256)) * 1000
    path.write_bytes(data)
    assert read_bytes(path) == data
    assert read_bytes(str(path), limits=dataclasses.replace(LIMITS, max_file_bytes=len(data))) == data
    (tmp_path / "empty.bin").write_bytes(b"")
    assert read_bytes(tmp_path / "empty.bin") == b""


def test_a_symbolic_link_to_a_regular_file_is_followed(tmp_path):
    (tmp_path / "real.json").write_bytes(b"{}")
    (tmp_path / "link.json").symlink_to(tmp_path / "real.json")
    assert read_bytes(tmp_path / "link.json") == b"{}"


def test_a_file_one_byte_over_the_limit_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "big.step"
    path.write_bytes(b"x" * 100_001)
    limits = dataclasses.replace(LIMITS, max_file_bytes=100_000)
    caught, peak = peak_bytes(read_bytes, path, what="STEP file", limits=limits)
    assert isinstance(caught, FormatError)
    assert str(caught) == (f"STEP file {str(path)!r} is 100001 bytes, more than the limit max_file_bytes = 100000 "
                           "bytes (a reader reads more with limits=dataclasses.replace(easement.limits.LIMITS, "
                           "max_file_bytes=...))")
    assert peak < 20_000  # the file was not read into memory
    assert read_bytes(path, limits=dataclasses.replace(limits, max_file_bytes=100_001)) == b"x" * 100_001


def test_the_default_limit_is_64_mib(tmp_path):
    path = tmp_path / "sparse.xml"
    with open(path, "wb") as handle:  # a sparse file: 64 MiB + 1 bytes that take no disk space
        handle.truncate(64 * 1024 * 1024 + 1)
    caught, peak = peak_bytes(read_bytes, path, what="LandXML file")
    assert isinstance(caught, FormatError) and "is 67108865 bytes" in str(caught)
    assert "max_file_bytes = 67108864 bytes" in str(caught) and peak < 100_000


@posix_only
@pytest.mark.parametrize("name", ["f.xml", "f.json", "f.step", "spec.toml"])
def test_a_fifo_is_refused_without_blocking(fifo, name):
    path = fifo(name)
    with pytest.raises(FormatError) as caught:
        read_bytes(path, what="input file")
    assert str(caught.value) == (f"input file {str(path)!r} is a named pipe (FIFO), not a regular file; "
                                 "easement reads regular files only")


@posix_only
def test_a_link_to_dev_zero_is_refused_without_reading(zero_link):
    path = zero_link("z.json")
    caught, peak = peak_bytes(read_bytes, path, what="design file")
    assert isinstance(caught, FormatError)
    assert "is a character device (such as /dev/zero), not a regular file" in str(caught)
    assert peak < 100_000


def test_folders_sockets_and_missing_files(tmp_path):
    with pytest.raises(FormatError, match=r"^DXF file '.*nope\.dxf' does not exist$"):
        read_bytes(tmp_path / "nope.dxf", what="DXF file")
    with pytest.raises(FormatError, match=r"^DXF file '.*' is a folder, not a file$"):
        read_bytes(tmp_path, what="DXF file")
    with pytest.raises(SpecError, match="path = 3.5 must be a file path"):
        read_bytes(3.5, error=SpecError)
    if hasattr(socket, "AF_UNIX") and sys.platform != "win32":
        path = tmp_path / "s.step"
        with socket.socket(socket.AF_UNIX) as server:
            server.bind(str(path))
            with pytest.raises(FormatError, match="is a socket, not a regular file"):
                read_bytes(path)


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root reads any file")
def test_an_unreadable_file(tmp_path):
    path = tmp_path / "secret.json"
    path.write_bytes(b"{}")
    path.chmod(0)
    with pytest.raises(FormatError, match="cannot read file .*secret.json.*Permission denied"):
        read_bytes(path)


def test_a_file_that_grows_while_it_is_read_is_cut_at_the_limit(tmp_path, monkeypatch):
    """A file whose size says 10 bytes but which holds more (it grew, or it is a /proc file) stops at the limit."""
    path = tmp_path / "growing.json"
    path.write_bytes(b"0123456789")
    real_read = os.read
    given = []

    def endless(fd, count):  # the file keeps growing: every read returns as much as asked
        data = real_read(fd, count) or b"x" * count
        given.append(len(data))
        return data

    monkeypatch.setattr(os, "read", endless)
    with pytest.raises(FormatError, match=r"grew while it was read to more than the limit max_file_bytes = 100 bytes"):
        read_bytes(path, limits=dataclasses.replace(LIMITS, max_file_bytes=100))
    assert given[0] == 10 and sum(given) == 101  # the file, then no more than the limit + 1 bytes in all


def test_over_limit_names_the_field_and_its_value():
    limits = dataclasses.replace(LIMITS, max_knots=7)
    assert over_limit("max_knots", limits) == (
        "more than the limit max_knots = 7 (a reader reads more with "
        "limits=dataclasses.replace(easement.limits.LIMITS, max_knots=...))")


# ------------------------------------------------------------- spec files
@posix_only
@pytest.mark.parametrize("name", ["spec.toml", "spec.json"])
def test_a_spec_fifo_or_dev_zero_is_a_spec_error(fifo, zero_link, name):
    path = fifo(name)
    with pytest.raises(SpecError, match=r"^spec file '.*' is a named pipe \(FIFO\), not a regular file"):
        read_mapping(path)
    link = zero_link("zero-" + name)
    caught, peak = peak_bytes(read_mapping, link)
    assert isinstance(caught, SpecError) and "is a character device" in str(caught)
    assert peak < 100_000


def test_a_spec_larger_than_the_limit(tmp_path):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps({"delta": 100.0, "pad": "x" * 200}))
    size = path.stat().st_size
    with pytest.raises(SpecError, match=rf"spec file .* is {size} bytes, more than the limit max_file_bytes = 100 "):
        read_mapping(path, limits=dataclasses.replace(LIMITS, max_file_bytes=100))
    assert read_mapping(path)[0]["delta"] == 100.0


# --------------------------------------------------- every reader uses it
def _readers():
    from easement.io.alignment_landxml import read_alignment_landxml
    from easement.io.design_json import load_design_json, read_design_json
    from easement.io.dxf import read_dxf
    from easement.io.iges import read_iges
    from easement.io.landxml import load_landxml, read_landxml
    from easement.io.read import read_spline
    from easement.io.spec import load_spec
    from easement.io.step import read_step

    return [(read_dxf, ".dxf"), (read_step, ".step"), (read_iges, ".iges"), (read_landxml, ".xml"),
            (load_landxml, ".xml"), (read_alignment_landxml, ".xml"), (read_design_json, ".json"),
            (load_design_json, ".json"), (read_spline, ".step"), (read_spline, ".json"), (load_spec, ".toml")]


@posix_only
@pytest.mark.parametrize("index", range(11))
def test_every_reader_refuses_a_fifo_and_dev_zero(fifo, zero_link, index):
    pytest.importorskip("ezdxf")
    reader, suffix = _readers()[index]
    with pytest.raises(EasementError, match=r"is a named pipe \(FIFO\), not a regular file"):
        reader(fifo(f"f{suffix}"))
    caught, peak = peak_bytes(reader, zero_link(f"z{suffix}"))
    assert caught is not None and "not a regular file" in str(caught), caught
    assert peak < 2_000_000


@pytest.mark.parametrize("index", range(11))
def test_every_reader_refuses_a_file_beyond_max_file_bytes(tmp_path, index):
    pytest.importorskip("ezdxf")
    reader, suffix = _readers()[index]
    path = tmp_path / f"big{suffix}"
    with open(path, "wb") as handle:
        handle.truncate(LIMITS.max_file_bytes + 1)
    caught, peak = peak_bytes(reader, path)
    assert caught is not None and "more than the limit max_file_bytes = 67108864 bytes" in str(caught), caught
    assert peak < 2_000_000


@pytest.mark.slow  # 3 cases: about 1.2 s of CPU
@posix_only
@pytest.mark.parametrize("command, name", [("design", "spec.toml"), ("design", "spec.json"),
                                           ("alignment", "route.toml")])
def test_the_command_line_refuses_a_fifo_spec_at_once(tmp_path, command, name):
    import subprocess

    path = tmp_path / name
    os.mkfifo(path)
    done = subprocess.run([sys.executable, "-m", "easement", command, str(path)], capture_output=True, text=True,
                          timeout=120)  # a blocking open would hang until the timeout fails the test
    assert done.returncode == 2 and done.stdout == "" and done.stderr.count("\n") == 1, done.stderr
    assert "is a named pipe (FIFO), not a regular file" in done.stderr and "Traceback" not in done.stderr
