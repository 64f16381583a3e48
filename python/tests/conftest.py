"""Fixtures of the Python tests: the dvrdiff command of the same build (DVRDIFF_BIN, set by
CTest), Debian's MRI head when it is installed, and small specs that render fast."""

import os
import pathlib
import shutil

import numpy
import pytest

import dvrdiff

HEAD = pathlib.Path("/usr/share/doc/libvolpack1-dev/examples/brainsmall.den")


@pytest.fixture(scope="session")
def dvrdiff_bin():
    path = os.environ.get("DVRDIFF_BIN") or shutil.which("dvrdiff")
    if not path:
        pytest.skip("no dvrdiff command (DVRDIFF_BIN not set)")
    return path


def read_den(path):
    """A VolPack .den file read here with NumPy alone (62-byte header, uint8 samples x
    fastest; dims are the shorts 25-27), independent of dvrdiff's reader."""
    raw = path.read_bytes()
    little = raw[0] == 1
    dims = numpy.frombuffer(raw[50:56], dtype="<i2" if little else ">i2")
    return numpy.frombuffer(raw[62:], dtype=numpy.uint8).reshape(tuple(int(d) for d in dims), order="F")


@pytest.fixture(scope="session")
def head_array():
    if not HEAD.exists():
        pytest.skip("%s is not installed (Debian's libvolpack1-dev)" % HEAD)
    return read_den(HEAD)


def small(preset, size=32, **items):
    """A preset at size x size pixels with extra items (dotted keys)."""
    o = {"image.width": size, "image.height": size}
    o.update(items)
    return dvrdiff.spec(preset, o)


def pytest_configure(config):
    """The tests are of the build tree's package (PYTHONPATH), never of an installed one."""
    root = os.environ.get("PYTHONPATH", "").split(os.pathsep)[0]
    if root and not os.path.abspath(dvrdiff.__file__).startswith(os.path.abspath(root)):
        raise pytest.UsageError("dvrdiff imported from %s, not from PYTHONPATH %s" % (dvrdiff.__file__, root))
