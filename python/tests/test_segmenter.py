# SPDX-License-Identifier: MIT
"""The ruptures-shaped estimator: fit once, predict the method's cuts or exactly n."""
import numpy as np
import pytest

import mocapseg
from conftest import SAMPLE


def test_predict_gives_the_segment_cuts_in_ruptures_convention():
    algo = mocapseg.Segmenter().fit(SAMPLE)
    bkps = algo.predict()
    assert bkps == [c - 1 for c in mocapseg.segment(SAMPLE).cuts.tolist()] + [3600]
    assert algo.result_.cuts.tolist() == [b + 1 for b in bkps[:-1]]


def test_predict_n_cuts_reuses_the_fit_and_gives_exactly_n():
    algo = mocapseg.Segmenter(m=10).fit(mocapseg.read(SAMPLE).features, 120.0)
    own = algo.predict()
    embedding = algo.embedding_
    for n in range(0, 12):
        bkps = algo.predict(n_cuts=n)
        assert len(bkps) == n + 1 and bkps[-1] == 3600
        assert bkps == sorted(set(bkps))
        if n < len(own) - 1:
            assert set(bkps) <= set(own)          # fewer cuts only remove some of the method's
        else:
            assert set(own) <= set(bkps)          # more only add
    assert algo.predict(n_bkps=3) == algo.predict(n_cuts=3)
    assert algo.embedding_ is not embedding and np.shares_memory(algo.embedding_, embedding)
    with pytest.raises(mocapseg.Error, match="cannot place 240 cuts in 240 clips"):
        algo.predict(n_cuts=240)


def test_predict_before_fit_and_bad_options():
    with pytest.raises(RuntimeError):
        mocapseg.Segmenter().predict()
    with pytest.raises(mocapseg.Error):
        mocapseg.Segmenter(k=1)
    with pytest.raises(TypeError):
        mocapseg.Segmenter(n_clusters=3)


def test_ruptures_example_swaps_in_for_kernel_cpd():
    rpt = pytest.importorskip("ruptures", reason="ruptures is not installed (pip install ruptures)")
    from ruptures.metrics import hausdorff, precision_recall

    features = mocapseg.read(SAMPLE).features
    # The sample's truth (data/sample_truth.tsv): segments end at frames 600, 1200, 1800, 2400, 3000.
    truth = [600, 1200, 1800, 2400, 3000, 3600]
    # Code written for ruptures: the estimator is the only line that changes.
    for make, step in ((lambda: rpt.KernelCPD(kernel="rbf", min_size=20), 15), (lambda: mocapseg.Segmenter(), 1)):
        bkps = make().fit(features[::step]).predict(n_bkps=5)
        bkps = [b * step for b in bkps[:-1]] + [3600]          # KernelCPD saw one row per clip
        assert len(bkps) == 6
        if step == 1:
            assert precision_recall(truth, bkps, margin=60) == (1.0, 1.0)
            assert hausdorff(truth, bkps) <= 60                    # 0.5 s


def test_the_fit_of_each_method_shows_its_own_points():
    features = mocapseg.read(SAMPLE).features
    kernel = mocapseg.Segmenter().fit(features, 120.0)
    means = kernel.clip_means_
    assert means.shape == (240, 56)                            # one mean feature row per clip of 15 frames
    assert np.allclose(means[3], features[45:60].mean(axis=0), atol=1e-6)
    with pytest.raises(mocapseg.Error, match="the kernel method has no spectral embedding"):
        kernel.embedding_
    paper = mocapseg.Segmenter(m=10).fit(features, 120.0)
    assert paper.embedding_.shape == (240, 10)
    with pytest.raises(mocapseg.Error, match="the paper's method keeps no clip means"):
        paper.clip_means_
