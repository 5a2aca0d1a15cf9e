# SPDX-License-Identifier: MIT
"""Motion given as bytes or a file object: the same features and cuts as the file, errors naming
the name given, and every mistake in the call refused rather than ignored."""
import io

import numpy as np
import pytest

import mocapseg
from conftest import ROOT, SAMPLE

SAMPLE_ASF = ROOT / "data" / "sample.asf"
BVH = ROOT / "tests" / "data" / "cgspeed.bvh"


def test_amc_bytes_with_skeleton_bytes_or_path_read_as_the_file():
    from_file = mocapseg.read(SAMPLE)
    for asf in (SAMPLE_ASF.read_bytes(), SAMPLE_ASF, bytearray(SAMPLE_ASF.read_bytes())):
        motion = mocapseg.read(SAMPLE.read_bytes(), format="amc", asf=asf, name="s3://lab/sample.amc")
        assert motion.path == "s3://lab/sample.amc"
        assert motion.fps == from_file.fps
        np.testing.assert_array_equal(motion.features, from_file.features)


def test_bytes_and_file_objects_segment_as_the_file():
    expected = mocapseg.segment(SAMPLE).cuts.tolist()
    assert len(expected) == 5
    data, asf = SAMPLE.read_bytes(), SAMPLE_ASF.read_bytes()
    result = mocapseg.segment(data, format="amc", asf=asf, name="memory://archive/sample.amc")
    assert result.cuts.tolist() == expected
    assert result.input == "memory://archive/sample.amc"
    assert mocapseg.segment(memoryview(data), name="x/sample.amc", asf=asf).cuts.tolist() == expected   # format by name
    with open(SAMPLE, "rb") as file:   # streamed in chunks; the name is the file's
        streamed = mocapseg.segment(file, asf=asf)
    assert streamed.cuts.tolist() == expected and streamed.input == str(SAMPLE)
    bvh = mocapseg.read(io.BytesIO(BVH.read_bytes()), format="bvh")
    np.testing.assert_array_equal(bvh.features, mocapseg.read(BVH).features)


def test_errors_in_bytes_name_the_name_and_line():
    lines = SAMPLE.read_text().splitlines(keepends=True)
    assert lines[4].startswith("root ")
    lines[4] = "root 0.0004 oops 0.2145 0.111 -0.0124 0.6738\n"
    with pytest.raises(mocapseg.Error) as error:
        mocapseg.segment("".join(lines).encode(), format="amc", asf=SAMPLE_ASF, name="s3://lab/86_01.amc")
    assert (error.value.file, error.value.line) == ("s3://lab/86_01.amc", 5)
    assert str(error.value).startswith("s3://lab/86_01.amc:5: ")
    with pytest.raises(mocapseg.Error, match=r"^s3://lab/take.amc: an AMC that is not a file needs its skeleton"):
        mocapseg.read(SAMPLE.read_bytes(), name="s3://lab/take.amc")
    with pytest.raises(mocapseg.Error, match=r"^<asf bytes>:\d+: "):
        mocapseg.read(SAMPLE.read_bytes(), format="amc", asf=b":version 1.10\n:units\n  mass x\n", name="s3://lab/t.amc")


def test_a_failing_file_object_is_a_one_line_error():
    class Broken(io.RawIOBase):
        def read(self, size=-1):
            raise OSError("connection reset by peer")

    with pytest.raises(mocapseg.Error, match=r"^s3://lab/t.bvh: cannot read: .*connection reset by peer$"):
        mocapseg.read(Broken(), name="s3://lab/t.bvh")


def test_mistakes_in_the_call_are_refused():
    data = SAMPLE.read_bytes()
    with pytest.raises(TypeError, match="format"):
        mocapseg.read(data, asf=SAMPLE_ASF)
    with pytest.raises(TypeError, match="for motion given as bytes"):
        mocapseg.segment(SAMPLE, format="bvh")
    with pytest.raises(mocapseg.Error, match="invalid option 'format'"):
        mocapseg.read(data, format="fbx", asf=SAMPLE_ASF)
    with pytest.raises(mocapseg.Error, match="unknown motion file type '.txt'"):
        mocapseg.read(data, name="notes.txt", asf=SAMPLE_ASF)


def test_file_objects_are_read_into_the_readers_buffer_or_by_read():
    class Counted(io.BytesIO):
        reads_into = 0

        def readinto(self, buffer):
            Counted.reads_into += 1
            return super().readinto(buffer)

    class ReadOnly(io.RawIOBase):   # read() alone; readinto() of its base class raises NotImplementedError
        def __init__(self, data):
            self.data = io.BytesIO(data)

        def read(self, size=-1):
            return self.data.read(size)

    expected = mocapseg.read(BVH).features
    np.testing.assert_array_equal(mocapseg.read(Counted(BVH.read_bytes()), format="bvh").features, expected)
    assert Counted.reads_into >= 1
    np.testing.assert_array_equal(mocapseg.read(ReadOnly(BVH.read_bytes()), format="bvh").features, expected)


def test_a_file_object_whose_readinto_misbehaves_is_a_one_line_error():
    class NonBlocking(io.BytesIO):
        def readinto(self, buffer):
            return None

    class Overfull(io.BytesIO):
        def readinto(self, buffer):
            return len(buffer) + 1

    with pytest.raises(mocapseg.Error, match=r"^s3://lab/t.bvh: expected a count of bytes from readinto\(\), found NoneType$"):
        mocapseg.read(NonBlocking(BVH.read_bytes()), name="s3://lab/t.bvh")
    with pytest.raises(mocapseg.Error, match=r"^s3://lab/t.bvh: cannot read: readinto\(\) returned \d+ for a buffer of \d+ bytes$"):
        mocapseg.read(Overfull(BVH.read_bytes()), name="s3://lab/t.bvh")
