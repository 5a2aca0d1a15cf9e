# SPDX-License-Identifier: MIT
"""The Python package against the CLI, hand-made arrays and human truth."""
import json
import threading

import numpy as np
import pytest

import mocapseg
from conftest import CMU, SAMPLE, SAMPLE_TRUTH, run_cli


def cli_cuts(*args):
    return [cut["frame"] for cut in run_cli(*args)["cuts"]]


def test_sample_gives_the_cli_cuts_and_lands_on_the_truth():
    result = mocapseg.segment(SAMPLE)
    assert result.cuts.tolist() == cli_cuts(SAMPLE)
    # The sample's own truth (data/sample_truth.tsv, from the generator): five changes of motion.
    truth = [line.split("\t") for line in SAMPLE_TRUTH.read_text().splitlines()[1:] if line.strip()]
    assert len(result.cuts) == len(truth) == 5
    scores = mocapseg.evaluate(result, SAMPLE_TRUTH)
    assert scores["tolerant"]["f1"] == 1.0
    assert scores["accuracy"] > 0.99


def test_options_are_the_cli_flags_and_reach_the_pipeline():
    result = mocapseg.segment(SAMPLE, method="paper", m=4, median_window=5, min_segment=10)
    assert result.cuts.tolist() == cli_cuts("--method", "paper", "--m", 4, "--median-window", 5, "--min-segment", 10, SAMPLE)
    params = result.to_dict()["parameters"]
    assert (params["m"], params["median_window"], params["min_segment"]) == (4, 5, 10)
    assert set(params) - {"method"} <= set(mocapseg.OPTIONS)
    kernel = mocapseg.segment(SAMPLE, penalty_s=2.0)
    assert kernel.cuts.tolist() == cli_cuts("--penalty-s", 2, SAMPLE)
    with pytest.raises(mocapseg.Error, match="invalid option 'method'"):
        mocapseg.segment(SAMPLE, method="spectral")


def test_a_keyword_only_one_method_uses_selects_that_method():
    methods = {name: method for name, method in mocapseg.OPTION_METHOD.items() if method}
    assert len(methods) >= 22                              # 10 of the paper's method, 12 (so far) of the kernel's
    for name, method in methods.items():
        default = mocapseg.OPTIONS[name][0]
        assert mocapseg.segment(SAMPLE, **{name: default}).to_dict()["parameters"]["method"] == method, name
    # The README's example runs the paper's method with the options given, as the CLI does.
    result = mocapseg.segment(SAMPLE, m=6, median_window=5)
    assert result.to_dict()["parameters"]["method"] == "paper"
    assert result.cuts.tolist() == cli_cuts("--m", 6, "--median-window", 5, SAMPLE)


def test_a_keyword_of_the_method_not_chosen_is_a_type_error_naming_it():
    for name, method in mocapseg.OPTION_METHOD.items():
        if method is None:                                 # both methods use it
            for chosen in ("kernel", "paper"):
                mocapseg.Segmenter(method=chosen, **{name: mocapseg.OPTIONS[name][0]})
            continue
        other = "kernel" if method == "paper" else "paper"
        for call in (lambda **o: mocapseg.segment(SAMPLE, **o), lambda **o: mocapseg.Segmenter(**o)):
            with pytest.raises(TypeError, match=f"option '{name}' belongs to the {method} method, not to the {other}"):
                call(method=other, **{name: mocapseg.OPTIONS[name][0]})
    with pytest.raises(TypeError, match="option 'm' belongs to the paper method and option 'penalty_s' to the kernel"):
        mocapseg.segment(SAMPLE, m=10, penalty_s=2.0)


def test_86_01_gives_the_cli_cuts_inside_the_human_intervals(cmu):
    path = cmu / "86_01.amc"
    result = mocapseg.segment(path)
    assert result.cuts.tolist() == cli_cuts(path)
    # Barbič et al.'s intervals (earliest, latest) of the six cuts of 86_01, widened by 0.5 s = 60
    # frames; a cut at frame c ends the segment at c - 1.
    intervals = [(500, 600), (1100, 1200), (1930, 2030), (2450, 2550), (3150, 3250), (4015, 4115)]
    assert len(result.cuts) == 6
    for cut, (lo, hi) in zip(result.cuts, intervals):
        assert lo - 60 <= cut - 1 <= hi + 60
    scores = mocapseg.evaluate(result, cmu / "truth" / "barbic2004.tsv")
    assert scores["predicted_cuts"] == 6 and scores["truth_cuts"] == 6
    assert scores["tolerant"]["f1"] == 1.0


def test_result_shapes_and_conversions():
    result = mocapseg.segment(SAMPLE)
    seg = result.segments
    assert seg.dtype.names == ("start_frame", "end_frame", "start_s", "end_s", "cluster", "behaviour")
    assert (seg["cluster"] == -1).all()                    # the kernel method clusters nothing
    assert result.behaviours == [f"B{b}" for b in seg["behaviour"]]   # one name per segment, by id
    assert seg["start_frame"][0] == 1 and seg["end_frame"][-1] == result.frames == 3600
    assert (seg["start_frame"][1:] == seg["end_frame"][:-1] + 1).all()
    assert result.cuts.tolist() == seg["start_frame"][1:].tolist()
    np.testing.assert_allclose(result.cut_times, (result.cuts - 1) / 120.0)
    numbers = result.frame_segments
    assert numbers.shape == (3600,)
    for i, s in enumerate(seg):
        assert (numbers[s["start_frame"] - 1:s["end_frame"]] == i).all()
    # The paper's method gives each segment its k-means cluster (m = 10: 0..9), alike in the JSON.
    paper = mocapseg.segment(SAMPLE, method="paper")
    assert ((paper.segments["cluster"] >= 0) & (paper.segments["cluster"] < 10)).all()
    assert [s["cluster"] for s in paper.to_dict()["segments"]] == paper.segments["cluster"].tolist()
    assert all("cluster" not in s for s in result.to_dict()["segments"])
    doc = json.loads(result.to_json())
    assert [c["frame"] for c in doc["cuts"]] == result.cuts.tolist()
    assert result.breakpoints() == [c - 1 for c in result.cuts.tolist()] + [3600]
    assert result.to_csv().splitlines()[0].startswith("start_frame,end_frame,start_s,end_s,cluster")


def test_to_dataframe_when_pandas_is_installed():
    pandas = pytest.importorskip("pandas", reason="pandas is not installed")
    frame = mocapseg.segment(SAMPLE).to_dataframe()
    assert list(frame.columns) == ["start_frame", "end_frame", "start_s", "end_s", "cluster", "behaviour"]
    assert isinstance(frame, pandas.DataFrame)


def test_an_array_of_two_motions_is_cut_at_the_change():
    # 8 dimensions: frames 0-749 oscillate in 0-3, 750-1499 in 4-7 (orthogonal clip subspaces).
    f = np.arange(1500)[:, None]
    c = np.arange(4)[None, :]
    wave = np.sin(0.3 * f + 1.1 * c) * (1 + 0.1 * c) + 0.05 * np.cos(2.3 * f * (c + 1))
    x = np.zeros((1500, 8))
    x[:750, :4] = wave[:750]
    x[750:, 4:] = wave[750:]
    result = mocapseg.segment(x, 120.0, method="paper", m=2, min_segment=5)
    assert result.cuts.tolist() == [751]
    # Fortran order and float32 are converted, and give the same cuts.
    assert mocapseg.segment(np.asfortranarray(x), 120.0, method="paper", m=2, min_segment=5).cuts.tolist() == [751]


def test_read_gives_the_features_the_segmenter_uses():
    motion = mocapseg.read(SAMPLE)
    assert motion.features.shape == (3600, 56) and motion.features.dtype == np.float64
    assert motion.fps == 120.0 and motion.frames == 3600 and len(motion.joints) == 14
    q = motion.features.reshape(3600, 14, 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=2), 1.0, atol=1e-9)   # unit quaternions
    assert (q[:, :, 0] >= 0).all()                                          # w >= 0
    assert mocapseg.segment(motion.features, motion.fps).cuts.tolist() == mocapseg.segment(SAMPLE).cuts.tolist()


def test_raw_readers():
    skeleton = mocapseg.read_asf(SAMPLE.with_suffix(".asf"))
    assert skeleton.bones[0]["name"] == "root"
    femur = next(b for b in skeleton.bones if b["name"] == "lfemur")
    assert femur["dofs"] == ["rx", "ry", "rz"]
    channels = mocapseg.read_amc(SAMPLE)
    assert channels.values.shape[0] == 3600
    assert channels.values.shape[1] == len(channels.columns)
    assert channels.columns[:3] == ["root.tx", "root.ty", "root.tz"]
    assert channels.frame_numbers[0] == 1 and channels.frame_numbers[-1] == 3600


def test_zero_copy_in_and_out():
    motion = mocapseg.read(SAMPLE)
    a, b = motion.features, motion.features
    assert np.shares_memory(a, b) and not a.flags.owndata      # views of the one C++ buffer
    x = np.ascontiguousarray(a)
    assert x is a                                             # already C-contiguous float64
    # The segmenter reads a C-contiguous float64 array where it is: the package hands it on as it is,
    # and fit_rows takes only such arrays (nanobind would otherwise have to copy).
    assert mocapseg._rows(x) is x
    with pytest.raises(TypeError):                            # fit_rows itself never copies
        mocapseg._core.fit_rows(np.asfortranarray(x), 120.0, {})
    with pytest.raises(TypeError):
        mocapseg._core.fit_rows(x.astype(np.float32), 120.0, {})


def test_errors_carry_file_line_and_message(tmp_path):
    bad = tmp_path / "sample.amc"
    lines = SAMPLE.read_text().splitlines()
    header = next(i for i, line in enumerate(lines) if line.strip() == "1")
    lines[header + 3] = lines[header + 3] + " 7"                # one value too many for that bone
    bad.write_text("\n".join(lines) + "\n")
    (tmp_path / "sample.asf").write_text(SAMPLE.with_suffix(".asf").read_text())
    with pytest.raises(mocapseg.Error) as caught:
        mocapseg.segment(bad)
    e = caught.value
    assert isinstance(e, ValueError)
    assert e.file == str(bad) and e.line == header + 4
    assert e.message.startswith("expected ") and str(e) == f"{bad}:{header + 4}: {e.message}"
    with pytest.raises(mocapseg.Error) as caught:
        mocapseg.segment(SAMPLE, median_window=4)
    assert caught.value.file is None and caught.value.line is None
    assert caught.value.message.startswith("invalid option 'median_window' (median window): must be odd")
    with pytest.raises(TypeError, match="unknown option 'medianwindow'"):
        mocapseg.segment(SAMPLE, medianwindow=5)
    with pytest.raises(mocapseg.Error, match="too few frames"):
        mocapseg.segment(np.zeros((10, 56)))
    with pytest.raises(mocapseg.Error):
        mocapseg.read(tmp_path / "missing.amc")


def test_odd_option_values_are_errors_not_defaults():
    # A rate that cannot be is refused, not replaced by the file's 120 fps.
    for fps in (-5.0, float("nan"), float("inf")):
        with pytest.raises(mocapseg.Error, match="option 'fps'"):
            mocapseg.segment(SAMPLE, fps=fps)
    motion = mocapseg.read(SAMPLE)
    for fps in (0.0, -5.0, float("nan")):
        with pytest.raises(mocapseg.Error, match="frame rate"):
            mocapseg.segment(motion, fps=fps)
    # Integers a field cannot hold are mocapseg.Error naming the field, not std::bad_cast.
    with pytest.raises(mocapseg.Error, match="option 'seed'.*from 0 to 18446744073709551615, got -1"):
        mocapseg.segment(SAMPLE, seed=-1)
    with pytest.raises(mocapseg.Error, match="option 'k'.*got 1099511627776"):
        mocapseg.segment(SAMPLE, k=2**40)
    with pytest.raises(mocapseg.Error, match="option 'joints'.*'lfemur' twice"):
        mocapseg.segment(SAMPLE, joints="lfemur,rfemur,lfemur")


def test_file_options_with_features_are_type_errors():
    motion = mocapseg.read(SAMPLE)
    for given in (dict(joints="lfemur"), dict(asf=SAMPLE.with_suffix(".asf")), dict(joint_map="user.map")):
        with pytest.raises(TypeError, match="motion files only"):
            mocapseg.segment(motion.features, **given)
        with pytest.raises(TypeError, match="motion files only"):
            mocapseg.segment(motion, **given)
        with pytest.raises(TypeError, match="motion files only"):
            mocapseg.Segmenter(**given).fit(motion.features, motion.fps)
    with pytest.raises(mocapseg.Error, match="option 'joint_map'.*AMC"):
        mocapseg.segment(SAMPLE, joint_map=SAMPLE)


def test_help_says_what_fps_changes():
    doc = " ".join(mocapseg.segment.__doc__.split())
    seconds = [name for name in mocapseg.OPTIONS if name.endswith("_s")]
    assert seconds and all(name in doc for name in seconds)
    assert "fps changes the cuts" in doc
    # What it says: with the default method the rate changes the cuts, with the paper's only the times.
    motion = mocapseg.read(SAMPLE)
    assert mocapseg.segment(motion, fps=30).cuts.tolist() != mocapseg.segment(motion, fps=120).cuts.tolist()
    paper = dict(method="paper", m=6)
    assert (mocapseg.segment(motion, fps=30, **paper).cuts.tolist() ==
            mocapseg.segment(motion, fps=120, **paper).cuts.tolist())


def test_two_threads_give_the_serial_results():
    motion = mocapseg.read(SAMPLE)
    expected = [mocapseg.segment(SAMPLE).cuts.tolist(), mocapseg.segment(motion.features, m=6).cuts.tolist()]
    got = [None, None]
    calls = [lambda: mocapseg.segment(SAMPLE), lambda: mocapseg.segment(motion.features, m=6)]

    def run(i):
        for _ in range(3):
            got[i] = calls[i]().cuts.tolist()

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == expected


def test_help_lists_every_option_under_its_method():
    doc = mocapseg.segment.__doc__
    headings = {None: doc.index("Both methods:"), "kernel": doc.index("The kernel method (the default"),
                "paper": doc.index("The paper's method")}
    for name, method in mocapseg.OPTION_METHOD.items():
        at = doc.index(f"    {name} = ")
        # Under its own heading: the last heading before it is its method's.
        assert max((h for h in headings.values() if h < at)) == headings[method], name


def test_group_behaviours_names_one_motion_alike_in_two_recordings():
    # The sample (walk 1-600, jump, walk, punch 1801-2400, leg kick, squat 3001-3600: its truth) and
    # the same motion rotated to start at the punch. Alone, each names behaviours in the order they
    # first appear, so the names disagree; grouped, each motion has one name in both.
    motion = mocapseg.read(SAMPLE)
    rotated = np.ascontiguousarray(np.vstack([motion.features[1800:], motion.features[:1800]]))
    a, b = mocapseg.segment(motion), mocapseg.segment(rotated, motion.fps)
    parts = {"walk": (1, 600), "jump": (601, 1200), "punch": (1801, 2400), "kick": (2401, 3000), "squat": (3001, 3600)}
    def in_b(start, end):   # the frames of the original's start..end in the rotated recording
        return (start - 1800, end - 1800) if start > 1800 else (start + 1800, end + 1800)
    def names():
        return {m: (_covering(a, *f), _covering(b, *in_b(*f))) for m, f in parts.items()}
    assert any(x != y for x, y in names().values())
    mocapseg.group_behaviours([a, b])
    assert all(x == y for x, y in names().values()), names()
    assert len({x for x, _ in names().values()}) == 5
    assert [s["behaviour"] for s in json.loads(b.to_json())["segments"]] == b.segments["behaviour"].tolist()
    with pytest.raises(ValueError, match="given twice"):
        mocapseg.group_behaviours([a, a])
    with pytest.raises(TypeError, match="penalty_s"):
        mocapseg.group_behaviours([a, b], penalty_s=2.0)
    # The options used take effect and are what the results report: a cross threshold of 0 merges
    # only segments of exactly the same frames, not all five motions.
    mocapseg.group_behaviours([a, b], behaviour_cross_threshold=0.0)
    assert json.loads(b.to_json())["parameters"]["behaviour_cross_threshold"] == 0.0
    assert sum(x == y for x, y in names().values()) < 5


def _covering(result, start, end):
    """The behaviour name of the segment covering most of frames start..end (1-based, inclusive)."""
    seg = result.segments
    overlap = np.minimum(seg["end_frame"], end) - np.maximum(seg["start_frame"], start) + 1
    return result.behaviours[int(np.argmax(overlap))]


def test_group_behaviours_names_the_exercises_both_subjects_do_alike(exercise):
    truth = {}
    for line in (exercise / "truth" / "fox2014_labels.tsv").read_text().splitlines()[1:]:
        trial, _, label, start, end = line.split("\t")
        truth.setdefault(trial, {})[label] = (int(start), int(end))
    a, b = mocapseg.segment(exercise / "13_29.amc"), mocapseg.segment(exercise / "14_14.amc")
    shared = sorted(set(truth["13_29"]) & set(truth["14_14"]))
    assert shared == ["ArmCircle", "JumpJack", "KneeRaise", "Squat", "Twist"]
    mocapseg.group_behaviours([a, b])
    names = {x: (_covering(a, *truth["13_29"][x]), _covering(b, *truth["14_14"][x])) for x in shared}
    assert all(in_a == in_b for in_a, in_b in names.values()), names
    assert len({in_a for in_a, _ in names.values()}) == 5   # five exercises, five names
    cli = run_cli("--shared-behaviours", exercise / "13_29.amc", exercise / "14_14.amc")
    assert [[s["behaviour"] for s in r["segments"]] for r in cli] == [r.segments["behaviour"].tolist() for r in (a, b)]
