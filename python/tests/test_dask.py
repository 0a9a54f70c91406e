"""A Dask distributed run of the dispersion example (200 samples, 2 worker processes, batches
of 50) gives, sample by sample, bit for bit, what direct calls in this process give."""

import numpy as np

import dispersion_dask as dd


def test_dask_run_of_200_samples_equals_direct_calls():
    base = dd.load_base()
    samples = dd.make_samples(base, 200, seed=7)
    freqs, errors, _ = dd.run_dask(base, samples, workers=2, batch=50)
    assert freqs.shape == (200, dd.N_FREQ)
    assert errors == [""] * 200
    for i, row in enumerate(samples):
        direct = dd.flexible_frequencies(dd.sample_model(base, row))
        assert freqs[i].tobytes() == direct.tobytes(), f"sample {i}: {freqs[i]} != {direct}"
    # The samples do vary the spectrum, and the nominal first flexible mode (2.763 Hz, README)
    # lies within their spread.
    assert np.ptp(freqs[:, 0]) > 0.01
    assert freqs[:, 0].min() < 2.763042 < freqs[:, 0].max()


def test_histogram_svg_is_well_formed():
    import xml.etree.ElementTree as ET

    svg = dd.histogram_svg(np.array([1.0, 2.0, 2.5, 3.0]), "t <&>", "x")
    root = ET.fromstring(svg)
    assert root.tag.endswith("svg")
    assert sum(1 for e in root.iter() if e.tag.endswith("rect")) == 1 + 40
