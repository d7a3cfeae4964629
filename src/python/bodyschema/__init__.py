"""bodyschema: where a robot's sensors are, from the time differences of arrival (TDOA)
of the changes they see (Sugiura, Matsubara and Katai). See docs/python.md.

    import bodyschema
    readings, names, truth = bodyschema.simulate("khepera-rotate", steps=5000, seed=1)
    positions = bodyschema.estimate(readings)
    print(bodyschema.procrustes_error(bodyschema.truth_for_estimate(truth, 2), positions))
"""
from typing import List as _List, Optional as _Optional, Sequence as _Sequence, Tuple as _Tuple

import numpy as _np

from ._core import (HAS_SIM, Estimator, __version__, align, align_to_reference, anchor_frame,
                    body_parts, candidate_pairs, estimate_arrivals, known_distance_scale, plot,
                    procrustes_error, read_arrivals, read_positions, read_recording,
                    relative_error, search_pairs, sparse_smacof, truth_for_estimate,
                    write_positions)

__all__ = ["Estimator", "estimate", "simulate", "estimate_arrivals", "relative_error",
           "procrustes_error", "align", "truth_for_estimate", "anchor_frame", "align_to_reference",
           "known_distance_scale", "body_parts", "plot", "read_recording", "read_positions",
           "read_arrivals", "write_positions", "candidate_pairs", "search_pairs", "sparse_smacof",
           "HAS_SIM", "__version__"]


def estimate(samples: _np.ndarray, names: _Optional[_Sequence[str]] = None,
             preset: str = "khepera", **options) -> _np.ndarray:
    """Positions (n x dim, TDOA samples, centred) from a whole recording.

    `samples` is rows x sensors (float64); `options` are Estimator's keywords (window,
    max_lag, stride, rate, dim, backend, method, mapper, follow_changes, smoothing,
    neighbours). The same numbers as
    `bodyschema estimate` on the same data. Raises ValueError for a recording shorter than
    w + 2T, a NaN, or a bad option.
    """
    samples = _np.ascontiguousarray(samples, dtype=_np.float64)
    if samples.ndim != 2:
        raise ValueError("samples must be a 2-D array (rows x sensors)")
    estimator = Estimator(samples.shape[1], preset,
                          names=list(names) if names is not None else None, **options)
    too_short = estimator.recording_too_short(samples.shape[0])
    if too_short:
        raise ValueError(too_short)
    estimator.add_samples(samples)
    snapshot = estimator.snapshot()
    if snapshot["status"] == "failed":
        raise ValueError(snapshot["message"])
    return snapshot["positions"]


def simulate(scenario: str, steps: _Optional[int] = None, seed: _Optional[int] = None,
             noise: _Optional[float] = None) -> _Tuple[_np.ndarray, _List[str], _np.ndarray]:
    """(readings, names, truth) of a scenario run in MuJoCo.

    `scenario` is a built-in name ("khepera-rotate", ...) or a scenario file; steps, seed
    and noise override the scenario's. readings is steps x sensors, each value as a recording
    written by `bodyschema simulate` holds it (6 significant digits); truth is sensors x 3,
    each sensor in its body's frame (m), where the run ends (after a move_sensor). Raises RuntimeError when bodyschema was built without
    the simulator, ValueError for a bad scenario.
    """
    if not HAS_SIM:
        raise RuntimeError("bodyschema was built without the simulator (BODYSCHEMA_BUILD_SIM=OFF)")
    from ._core import _simulate
    return _simulate(scenario, steps, seed, noise)
