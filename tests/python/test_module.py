"""The Python module against the command line: the same numbers on the same data,
the same one-line errors, a picklable state, and the example of docs/python.md."""
import os
import pickle
import re
import shutil
import subprocess

import numpy as np
import pytest

import bodyschema

CLI = os.environ["BODYSCHEMA_CLI"]
SOURCE = os.environ["BODYSCHEMA_SOURCE_DIR"]
needs_sim = pytest.mark.skipif(not bodyschema.HAS_SIM, reason="built without the simulator")


def format_number(value: float) -> str:
    """The CLI's FormatNumber: up to 9 significant digits, shortest form, -0 as 0."""
    return "0" if value == 0 else "%.9g" % value


def positions_csv(names, positions) -> str:
    axes = "xyz"[: positions.shape[1]]
    lines = ["sensor," + ",".join(axes)]
    for name, row in zip(names, positions):
        lines.append(name + "," + ",".join(format_number(v) for v in row))
    return "\n".join(lines) + "\n"


def sweep(n=6, rows=3000, seed=5):
    rng = np.random.default_rng(seed)
    layout = rng.uniform(-1, 1, size=(n, 2))
    t = np.arange(rows)[:, None]
    angle = 2 * np.pi * t / 2000.0
    direction = np.concatenate([np.cos(angle), np.sin(angle)], axis=1)
    delay = 30.0 * (direction @ layout.T)
    phase = rng.uniform(0, 2 * np.pi, 6)
    omega = 2 * np.pi / rng.uniform(40, 400, 6)
    samples = sum(np.sin(w * (t - delay) + p) for w, p in zip(omega, phase))
    return layout, np.round(samples, 6)


@pytest.fixture
def recording(tmp_path):
    layout, samples = sweep()
    names = ["a", "b", "c", "d", "e", "f"]
    path = tmp_path / "rec.csv"
    with open(path, "w") as f:
        f.write("t," + ",".join(names) + "\n")
        for k, row in enumerate(samples):
            f.write(str(k) + "," + ",".join(format_number(v) for v in row) + "\n")
    return path, names, layout


def cli(*args, cwd=None):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd)


def test_estimate_gives_the_numbers_of_the_command_line(recording, tmp_path):
    path, names, _ = recording
    out = tmp_path / "pos.csv"
    assert cli("estimate", path, "--rate", "0.01", "-o", out).returncode == 0
    samples, read_names = bodyschema.read_recording(str(path))
    assert read_names == names
    positions = bodyschema.estimate(samples, names, rate=0.01)
    assert positions.shape == (6, 2)
    assert positions_csv(names, positions) == out.read_text()


def test_the_robust_method_gives_the_numbers_of_the_command_line(recording, tmp_path):
    path, names, layout = recording
    out = tmp_path / "robust.csv"
    result = cli("estimate", path, "--method", "robust", "-o", out)
    assert result.returncode == 0, result.stderr
    samples, _ = bodyschema.read_recording(str(path))
    positions = bodyschema.estimate(samples, names, method="robust")
    assert positions_csv(names, positions) == out.read_text()
    estimator = bodyschema.Estimator(6, method="robust")
    assert estimator.options["method"] == "robust"
    assert estimator.options["mapper"] == "weighted-smacof"
    estimator.add_samples(samples)
    snapshot = estimator.snapshot()
    assert snapshot["window_used"] >= 60 and snapshot["max_lag_used"] >= 1
    assert bodyschema.procrustes_error(layout, snapshot["positions"]) < 0.1
    with pytest.raises(ValueError, match=r"^method fast: must be paper, robust, similarity or fused$"):
        bodyschema.Estimator(6, method="fast")


def test_the_similarity_method_is_the_command_lines_and_numpys_correlation(recording, tmp_path):
    path, names, _ = recording
    out = tmp_path / "similarity.csv"
    result = cli("estimate", path, "--method", "similarity", "--neighbours", "3", "-o", out)
    assert result.returncode == 0, result.stderr
    samples, _ = bodyschema.read_recording(str(path))
    positions = bodyschema.estimate(samples, names, method="similarity", neighbours=3)
    assert positions_csv(names, positions) == out.read_text()
    estimator = bodyschema.Estimator(6, method="similarity", smoothing=4)
    assert estimator.options["mapper"] == "isomap"
    estimator.add_samples(samples)
    # numpy: each signal averaged over its newest 4 samples, then Pearson
    kernel = np.ones(4) / 4
    smoothed = np.stack([np.convolve(c, kernel, "valid") for c in samples.T], axis=1)
    expected = np.corrcoef(smoothed.T)
    assert np.allclose(estimator.snapshot()["correlation_statistic"], expected, atol=1e-9)
    # a swept field moves every signal: none rests until touched
    assert list(estimator.snapshot()["event_like_sensors"]) == []
    # a taxel at rest (noise about 0.2) but for presses of 1 is event-like
    rng = np.random.default_rng(3)
    taxels = np.column_stack([samples, 0.2 + 0.01 * rng.standard_normal(len(samples))])
    taxels[(np.arange(len(samples)) % 97) < 6, 6] += 1.0
    skin = bodyschema.Estimator(7, method="similarity")
    skin.add_samples(taxels)
    assert list(skin.snapshot()["event_like_sensors"]) == [6]
    # Isomap's graph: as given, or the data's (of 6 sensors: every pair); none for lags
    assert estimator.snapshot()["neighbour_graph"] == {"neighbours": 5, "mutual": False}
    given = bodyschema.Estimator(6, method="similarity", neighbours=3)
    given.add_samples(samples)
    assert given.snapshot()["neighbour_graph"] == {"neighbours": 3, "mutual": False}
    paper = bodyschema.Estimator(6)
    paper.add_samples(samples)
    assert paper.snapshot()["neighbour_graph"] is None
    with pytest.raises(ValueError, match=r"^neighbours 6 must be below the 6 sensors$"):
        bodyschema.Estimator(6, method="similarity", neighbours=6)


def test_candidate_pairs_are_the_command_lines(recording, tmp_path):
    path, names, _ = recording
    out = tmp_path / "pairs.csv"
    result = cli("estimate", path, "--rate", "0.01", "--pairs", "nearest", "2", "-o", out)
    assert result.returncode == 0, result.stderr
    samples, _ = bodyschema.read_recording(str(path))
    estimator = bodyschema.Estimator(6, rate=0.01, pairs=2)
    assert estimator.options["pairs"] == 2
    assert estimator.options["mapper"] == "sparse-smacof"
    estimator.add_samples(samples)
    assert positions_csv(names, estimator.snapshot()["positions"]) == out.read_text()
    assert bodyschema.Estimator(6, pairs="auto").options["pairs"] == "all"  # below 2,048
    for bad in (0, True, "some", 2.5, 10**20, -1):
        with pytest.raises(ValueError, match=r"^pairs .*: must be 'all', 'auto' or a whole"):
            bodyschema.Estimator(6, pairs=bad)
    with pytest.raises(ValueError, match=r"^nearest pairs 6: K must be 1 to 5"):
        bodyschema.Estimator(6, pairs=6)


def test_the_fused_method_is_the_command_lines(recording, tmp_path):
    path, names, _ = recording
    out = tmp_path / "fused.csv"
    result = cli("estimate", path, "--method", "fused", "-o", out)
    assert result.returncode == 0, result.stderr
    samples, _ = bodyschema.read_recording(str(path))
    positions = bodyschema.estimate(samples, names, method="fused")
    assert positions_csv(names, positions) == out.read_text()
    assert bodyschema.Estimator(6, method="fused").options["smoothing"] == 3
    assert bodyschema.Estimator(6, method="fused").options["activity_window"] == 0  # from the data
    estimator = bodyschema.Estimator(6, method="fused", smoothing=4, follow_changes=False)
    assert estimator.options["activity_window"] == 4
    assert estimator.options["mapper"] == "nonmetric-smacof"
    assert estimator.options["follow_changes"] is False
    with pytest.raises(ValueError, match=r"^mapper isomap: the fused method maps its cues"):
        bodyschema.Estimator(6, method="fused", mapper="isomap")


def test_following_changes_is_the_command_lines(recording, tmp_path):
    path, names, _ = recording
    samples, _ = bodyschema.read_recording(str(path))
    out = tmp_path / "still.csv"
    result = cli("estimate", path, "--method", "robust", "--follow-changes", "off", "-o", out)
    assert result.returncode == 0, result.stderr
    positions = bodyschema.estimate(samples, names, method="robust", follow_changes=False)
    assert positions_csv(names, positions) == out.read_text()
    following = bodyschema.Estimator(6, method="robust")
    assert following.options["follow_changes"] is True
    following.add_samples(samples)
    snapshot = following.snapshot()
    # a steady sweep: nothing restarted
    assert snapshot["restart_count"].shape == (6, 6)
    assert not snapshot["restart_count"].any()
    resumed = bodyschema.Estimator.from_state(following.state)
    assert resumed.options["follow_changes"] is True
    still = bodyschema.Estimator(6, method="robust", follow_changes=False)
    assert still.options["follow_changes"] is False
    still.add_samples(samples)
    assert "restart_count" not in still.snapshot()
    paper = bodyschema.Estimator(6)
    assert paper.options["follow_changes"] is False
    with pytest.raises(ValueError, match=r'^follow_changes: needs method="robust"'):
        bodyschema.Estimator(6, follow_changes=True)


def two_part(rows=8000, seed=3):
    """Six sensors on a chassis turning every 210 samples, four on a turret every 130."""
    rng = np.random.default_rng(seed)
    t = np.arange(rows)[:, None]
    chassis = 2 * np.pi * t / 210.0 + np.array([0.0, 0.6, 1.2, 2.5, 3.6, 4.9])
    turret = 2 * np.pi * t / 130.0 + np.array([0.0, 1.57, 3.14, 4.71])
    angles = np.concatenate([chassis, turret], axis=1)
    return np.exp(2 * (np.cos(angles) - 1)) + rng.normal(0, 0.1, angles.shape)


def test_body_parts_are_the_command_lines(tmp_path):
    samples = two_part()
    names = ["s%d" % i for i in range(10)]
    path = tmp_path / "two.csv"
    np.savetxt(path, samples, delimiter=",", header=",".join(names), comments="", fmt="%.6g")
    result = cli("estimate", path, "--parts", tmp_path / "parts.csv")
    assert result.returncode == 0, result.stderr
    estimator = bodyschema.Estimator(10)
    estimator.add_samples(np.loadtxt(path, delimiter=",", skiprows=1))
    spread = estimator.snapshot()["lag_spread"]
    assert spread.shape == (10, 10) and np.allclose(spread, spread.T)
    parts = bodyschema.body_parts(spread)
    assert parts["num_parts"] == 2
    assert list(parts["part"]) == [1] * 6 + [2] * 4
    assert parts["silhouette"] >= 0.35
    lines = (tmp_path / "parts.csv").read_text().splitlines()
    assert lines[0] == "sensor,part"
    assert [int(line.split(",")[1]) for line in lines[1:]] == list(parts["part"])
    assert bodyschema.body_parts(spread, num_parts=3)["num_parts"] == 3
    with pytest.raises(ValueError, match=r"^body parts: 11 parts of 10 sensors$"):
        bodyschema.body_parts(spread, num_parts=11)
    # every method splits on its correlation spreads, as the command line does
    result = cli("estimate", path, "--method", "fused", "--parts", tmp_path / "fused.csv")
    assert result.returncode == 0, result.stderr
    fused = bodyschema.Estimator(10, method="fused")
    fused.add_samples(np.loadtxt(path, delimiter=",", skiprows=1))
    snapshot = fused.snapshot()
    assert snapshot["part_silhouette_needed"] == 0.45
    parts = bodyschema.body_parts(snapshot["part_spread"],
                                  silhouette_needed=snapshot["part_silhouette_needed"])
    assert list(parts["part"]) == [1] * 6 + [2] * 4
    lines = (tmp_path / "fused.csv").read_text().splitlines()
    assert [int(line.split(",")[1]) for line in lines[1:]] == list(parts["part"])
    # with the signals' correlations the partial correlations are cut first,
    # as the command line does: the same parts, and what the cuts found
    r = snapshot["part_signal_correlation"]
    assert r.shape == (10, 10) and np.allclose(np.diag(r), 1) and np.allclose(r, r.T)
    cut = bodyschema.body_parts(snapshot["part_spread"],
                                silhouette_needed=snapshot["part_silhouette_needed"],
                                signal_correlation=r)
    assert list(cut["part"]) == [int(line.split(",")[1]) for line in lines[1:]]
    assert cut["link_share"] > 0.0 and isinstance(cut["by_cuts"], bool)
    assert all(c < 0.45 for c in cut["cuts"]) and len(cut["cuts"]) == (1 if cut["by_cuts"] else 0)
    with pytest.raises(ValueError, match=r"^body parts: the correlations and the spreads differ"):
        bodyschema.body_parts(snapshot["part_spread"], signal_correlation=np.eye(3))


def test_estimator_in_blocks_equals_one_call_and_snapshot_has_the_arrays(recording):
    path, names, layout = recording
    samples, _ = bodyschema.read_recording(str(path))
    estimator = bodyschema.Estimator(6, "khepera", names=names)
    updates = sum(estimator.add_samples(block) for block in np.array_split(samples, 7))
    estimator.add_samples(samples[0])  # one row
    snapshot = estimator.snapshot()
    assert updates == snapshot["updates"] - (1 if (3001 - 240) % 10 == 0 else 0)
    assert snapshot["status"] == "ok" and snapshot["message"] == ""
    for key, shape in [("positions", (6, 2)), ("lag_statistic", (6, 6)),
                       ("correlation_statistic", (6, 6)), ("counts", (6, 6)),
                       ("dissimilarities", (6, 6)), ("known", (6, 6))]:
        assert snapshot[key].shape == shape, key
    lags = snapshot["lag_diagnostics"]
    assert lags["updates"] == snapshot["updates"]
    assert lags["pair_updates"] == 6 * 5 * lags["updates"]
    assert 0 <= lags["on_edge"] + lags["weak"] <= lags["measured"] <= lags["pair_updates"]
    # the earlier names: the same arrays
    assert snapshot["tdoa_average"] is snapshot["lag_statistic"]
    assert snapshot["correlation_average"] is snapshot["correlation_statistic"]
    assert snapshot["samples_seen"] == 3001
    assert snapshot["unmeasured_sensors"] == []
    # a sensible layout (a scrambled one scores about 1)
    assert bodyschema.procrustes_error(layout, snapshot["positions"]) < 0.1
    # the similarity method searches no lags: the same arrays, of zeros
    similarity = bodyschema.Estimator(6, "khepera", names=names, method="similarity")
    similarity.add_samples(samples)
    snapshot = similarity.snapshot()
    for key in ("lag_statistic", "counts", "lag_spread"):
        assert snapshot[key].shape == (6, 6), key
        assert not snapshot[key].any(), key
    assert snapshot["lag_diagnostics"]["pair_updates"] == 0
    assert snapshot["correlation_statistic"].shape == (6, 6)
    assert snapshot["part_spread"].any()


def test_every_backend_gives_the_command_lines_numbers(recording, tmp_path):
    path, names, layout = recording
    samples, _ = bodyschema.read_recording(str(path))
    for backend in ("fft", "float32", "direct"):
        out = tmp_path / (backend + ".csv")
        assert cli("estimate", path, "--backend", backend, "-o", out).returncode == 0
        estimator = bodyschema.Estimator(6, backend=backend)
        assert estimator.options["backend"] == backend
        estimator.add_samples(samples)
        positions = estimator.snapshot()["positions"]
        assert positions_csv(names, positions) == out.read_text(), backend
        assert bodyschema.procrustes_error(layout, positions) < 0.1
    with pytest.raises(ValueError, match=r"^backend fftw: must be auto, direct, float32, fft or "
                                         r"reference \(did you mean 'fft'\?\)$"):
        bodyschema.Estimator(6, backend="fftw")


def test_errors_are_value_errors_with_the_command_lines_messages(recording):
    with pytest.raises(ValueError, match=r"^window 1 must be >= 2$"):
        bodyschema.Estimator(6, window=1)
    with pytest.raises(ValueError, match=r"3 sensors are too few for dim 3 \(need at least 4\)"):
        bodyschema.Estimator(3, "quadruped")
    with pytest.raises(ValueError, match=r"^10 samples, but window 60 \+ 2 x max-lag 90 needs "
                                         r"at least 240$"):
        bodyschema.estimate(np.zeros((10, 4)))
    estimator = bodyschema.Estimator(4)
    estimator.add_samples(np.ones(4))
    with pytest.raises(ValueError, match=r"sensor 2 of sample 1 is NaN"):
        estimator.add_samples(np.array([1.0, 2.0, np.nan, 4.0]))
    assert estimator.samples_seen == 1  # nothing of the bad sample was kept
    with pytest.raises(ValueError, match="shape"):
        estimator.add_samples(np.ones((3, 5)))
    with pytest.raises(ValueError, match=r"cannot open file"):
        bodyschema.read_recording("/nonexistent.csv")


def test_state_pickles_and_reads_the_command_lines_state_files(recording, tmp_path):
    path, names, _ = recording
    samples, _ = bodyschema.read_recording(str(path))
    estimator = bodyschema.Estimator(6, rate=0.02, names=names)
    estimator.add_samples(samples[:1700])
    copy = pickle.loads(pickle.dumps(estimator))
    for e in (estimator, copy):
        e.add_samples(samples[1700:])
    assert np.array_equal(copy.snapshot()["positions"], estimator.snapshot()["positions"])
    assert copy.names == names and copy.options["rate"] == 0.02
    # a state written by the command line, resumed here
    state = tmp_path / "s.bin"
    assert cli("estimate", path, "--rate", "0.02", "--save-state", state, "-o",
               "/dev/null").returncode == 0
    resumed = bodyschema.Estimator.from_state(state.read_bytes())
    assert np.array_equal(resumed.snapshot()["positions"], estimator.snapshot()["positions"])
    with pytest.raises(ValueError, match="corrupted state file"):
        broken = bytearray(state.read_bytes())
        broken[100] ^= 1
        bodyschema.Estimator.from_state(bytes(broken))


def test_error_measures():
    truth = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 2.0], [1.0, 1.0]])
    rotated = truth @ np.array([[0.0, -1.0], [1.0, 0.0]]) * 3.0 + 5.0
    assert bodyschema.procrustes_error(truth, rotated) < 1e-12
    assert bodyschema.relative_error(truth, rotated) < 1e-12
    aligned, error = bodyschema.align(truth, rotated)
    assert error < 1e-12 and np.allclose(aligned, truth)
    with pytest.raises(ValueError, match="NaN"):
        bodyschema.procrustes_error(truth, np.full((4, 2), np.nan))


@needs_sim
def test_simulate_gives_the_recording_and_truth_of_the_command_line(tmp_path):
    rec, truth_file = tmp_path / "r.csv", tmp_path / "t.csv"
    assert cli("simulate", "khepera-rotate", "--steps", 600, "--seed", 3, "-o", rec, "--truth",
               truth_file).returncode == 0
    readings, names, truth = bodyschema.simulate("khepera-rotate", steps=600, seed=3)
    samples, cli_names = bodyschema.read_recording(str(rec))
    assert names == cli_names
    assert np.array_equal(readings, samples)
    assert np.array_equal(truth, bodyschema.read_positions(str(truth_file), names))
    with pytest.raises(ValueError, match="no such scenario"):
        bodyschema.simulate("khepera-dance")


@needs_sim
def test_the_example_of_docs_python_md_runs():
    text = open(os.path.join(SOURCE, "docs", "python.md")).read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "docs/python.md has no python example"
    namespace = {}
    exec(compile(blocks[0], "docs/python.md", "exec"), namespace)
    assert namespace["error"] < 0.1


@pytest.mark.skipif(shutil.which("gnuplot") is None, reason="gnuplot is not installed")
def test_plot_draws_a_png_and_an_svg(tmp_path, recording):
    path, names, layout = recording
    samples, _ = bodyschema.read_recording(str(path))
    positions = bodyschema.estimate(samples, names)
    bodyschema.plot(positions, str(tmp_path / "l.png"), names)
    assert (tmp_path / "l.png").read_bytes()[1:4] == b"PNG"
    bodyschema.plot(positions, str(tmp_path / "l.svg"), names, truth=layout)
    svg = (tmp_path / "l.svg").read_text()
    assert "Procrustes error" in svg and "true (o)" in svg
    with pytest.raises(ValueError, match="must end in .png or .svg"):
        bodyschema.plot(positions, str(tmp_path / "l.jpg"))


@needs_sim
def test_examples_notebook_runs(tmp_path):
    result = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "examples", "notebook.py")],
                            capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "Procrustes error" in result.stdout
    assert (tmp_path / "khepera_layout.png").read_bytes()[1:4] == b"PNG"


def test_one_estimator_is_safe_under_threads():
    """Threads that share an estimator lose no sample, and a pickle taken while another
    thread adds samples loads: every call holds the estimator's own lock."""
    import threading

    _, samples = sweep()
    block = np.ascontiguousarray(samples[:1000])
    for attempt in range(3):  # a stress loop: a race would show in one of them
        shared = bodyschema.Estimator(6, backend="direct")
        pickles = []

        def feed():
            for _ in range(20):
                shared.add_samples(block)
                for row in block[:5]:
                    shared.add_samples(row)

        def save():
            for _ in range(20):
                pickles.append(pickle.dumps(shared))
                shared.snapshot()

        threads = [threading.Thread(target=feed) for _ in range(2)]
        threads.append(threading.Thread(target=save))
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert shared.samples_seen == 2 * 20 * (len(block) + 5), attempt
        for p in pickles:
            seen = pickle.loads(p).samples_seen
            assert 0 <= seen <= shared.samples_seen


def test_names_and_numbers_are_checked_as_the_command_line_checks_them():
    """Names the command line would refuse (so a state it could not resume) and bools
    given for numbers are one-line ValueErrors."""
    for names, reason in [
        (["a", "a,b", "c"], "sensor 2 ('a,b') holds a comma (the CSV separator)"),
        (["a", "b", "a"], "sensor 3 ('a') has the name of sensor 1"),
        (["", "b", "c"], "sensor 1 ('') is empty"),
        (["a", "b\nc", "d"], "sensor 2 ('b\\x0ac') holds a control character"),
        (["a", "b", "x\0"], "sensor 3 ('x\\x00') holds a control character"),
        (["#a", "b", "c"], "sensor 1 ('#a') begins with '#' (a comment in CSV)"),
    ]:
        with pytest.raises(ValueError) as error:
            bodyschema.Estimator(3, names=names)
        assert str(error.value) == "names: " + reason
    with pytest.raises(ValueError, match=r"^rate True: must be a number, not a bool$"):
        bodyschema.Estimator(3, rate=True)
    with pytest.raises(ValueError, match=r"^window '60': must be an integer$"):
        bodyschema.Estimator(3, window="60")
    assert bodyschema.Estimator(3, rate=0.01, window=np.int64(50)).options["window"] == 50


def test_a_misspelt_keyword_a_repr_and_a_clean_namespace():
    """A typo in a keyword is one line naming the keyword it meant; an estimator says what it
    is; the package exports its own names only."""
    with pytest.raises(TypeError) as error:
        bodyschema.Estimator(6, windw=30)
    assert str(error.value) == "Estimator: unknown keyword 'windw' (did you mean 'window'?)"
    _, samples = sweep()
    with pytest.raises(TypeError, match=r"^Estimator: unknown keyword 'methd' \(did you mean "
                                        r"'method'\?\)$"):
        bodyschema.estimate(samples, methd="robust")
    with pytest.raises(ValueError, match=r"^follow_changes 1: must be True or False$"):
        bodyschema.Estimator(6, method="robust", follow_changes=1)
    estimator = bodyschema.Estimator(6, method="robust")
    estimator.add_samples(samples[:500])
    assert repr(estimator) == ("<bodyschema.Estimator: 6 sensors, robust method, w 60, T 90, "
                               "500 samples seen, 0 updates>")
    public = {name for name in dir(bodyschema) if not name.startswith("_")}
    assert not public & {"np", "List", "Optional", "Sequence", "Tuple"}, public
    assert set(bodyschema.__all__) <= set(dir(bodyschema))


def test_large_arrays_candidate_pairs_their_lags_and_a_sparse_map():
    # 120 sensors on a line under a wave that sweeps along it: near sensors
    # correlate, a pair's lag grows with its distance
    rng = np.random.default_rng(4)
    n, w, T = 120, 40, 30
    x = np.sort(rng.uniform(0.0, 1.0, n))
    t = np.arange(w + 2 * T)[:, None]
    delay = 25.0 * x[None, :]  # samples: the far end sees a change 25 samples later
    samples = np.sin(0.15 * (t - delay)) + 0.5 * np.sin(0.07 * (t - delay)) \
        + 0.01 * rng.standard_normal((w + 2 * T, n))
    # 12 partners: the start's shortest paths of one update's integer lags need
    # enough of them (docs/method.md, "Sparse weighted SMACOF")
    pairs = bodyschema.candidate_pairs(samples, nearest=12, far=1, seed=3)
    assert pairs.shape[1] == 2 and pairs.dtype.kind == "i"
    assert np.all(pairs[:, 0] < pairs[:, 1])
    assert len({tuple(p) for p in pairs}) == len(pairs)
    # nearest partners by correlation are near on the line
    near = np.abs(x[pairs[:, 0]] - x[pairs[:, 1]])
    assert np.median(near) < 0.05
    ordered = np.concatenate([pairs, pairs[:, ::-1]])
    lags = bodyschema.search_pairs(samples, w, T, ordered, backend="direct")
    reference = bodyschema.search_pairs(samples, w, T, ordered, backend="reference")
    assert np.array_equal(lags["tdoa"], reference["tdoa"])
    assert np.array_equal(lags["valid"], reference["valid"])
    assert lags["valid"].all()
    # the two orders of a pair: lags of opposite sign (eq. 3's convention; the
    # windows of the two orders differ, so within a sample)
    half = len(pairs)
    assert np.mean(np.abs(lags["tdoa"][:half] + lags["tdoa"][half:]) <= 1) > 0.95
    d = 0.5 * (np.abs(lags["tdoa"][:half]) + np.abs(lags["tdoa"][half:]))
    keep = d > 0
    mapped = bodyschema.sparse_smacof(n, pairs[keep], d[keep], np.ones(keep.sum()), dim=1)
    assert mapped["status"] == "ok", mapped["message"]
    measured = [i for i in range(n) if i not in mapped["unmeasured_sensors"]]
    # the line comes back, in samples of lag along it (or mirrored)
    assert abs(np.corrcoef(mapped["positions"][measured, 0], x[measured])[0, 1]) > 0.99
    extent = np.ptp(mapped["positions"][measured, 0])
    assert 22.0 < extent < 28.0  # 25 samples end to end
    again = bodyschema.sparse_smacof(n, pairs[keep], d[keep], np.ones(keep.sum()), dim=1,
                                     start=mapped["positions"])
    assert again["iterations"] <= mapped["iterations"]
    with pytest.raises(ValueError, match="nearest 120 must be 1 .. 119"):
        bodyschema.candidate_pairs(samples, nearest=120)
    with pytest.raises(ValueError, match="window \\+ 2 max_lag rows"):
        bodyschema.search_pairs(samples, w, T + 1, ordered)
    with pytest.raises(ValueError, match="outside the 120 sensors"):
        bodyschema.search_pairs(samples, w, T, np.array([[0, 120]]))
    with pytest.raises(ValueError, match="one entry per pair"):
        bodyschema.sparse_smacof(n, pairs, d[:3], np.ones(3))
    with pytest.raises(ValueError, match="listed twice"):
        bodyschema.sparse_smacof(n, np.array([[0, 1], [0, 1]]), np.ones(2), np.ones(2))
