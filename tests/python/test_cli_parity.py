"""Frames, arrival times and exports in Python against the command line: the same positions
and bytes from the same data, and one-line errors."""
import os
import subprocess

import numpy as np
import pytest

import bodyschema

CLI = os.environ["BODYSCHEMA_CLI"]


def write_recording(path, n=6, rows=3000, seed=3):
    """A plane sweeping round a random 2D layout (the CLI tests' SweepRecording, in short)."""
    rng = np.random.default_rng(seed)
    layout = rng.uniform(-1, 1, size=(n, 2))
    t = np.arange(rows)[:, None]
    angle = 2 * np.pi * t / 2000.0
    delay = 30.0 * (np.concatenate([np.cos(angle), np.sin(angle)], axis=1) @ layout.T)
    samples = np.sin(2 * np.pi * (t - delay) / 97.0) + np.sin(2 * np.pi * (t - delay) / 331.0)
    names = ["s%d" % (i + 1) for i in range(n)]
    with open(path, "w") as out:
        out.write(",".join(names) + "\n")
        for row in samples:
            out.write(",".join("%.9g" % v for v in row) + "\n")
    return names, layout


def estimate(tmp_path, *arguments):
    out = tmp_path / "p.csv"
    subprocess.run([CLI, "estimate", str(tmp_path / "rec.csv"), "-o", str(out), *arguments],
                   check=True, capture_output=True)
    names = [line.split(",")[0] for line in out.read_text().splitlines()[1:]]
    return bodyschema.read_positions(str(out), names)


def test_anchor_frame_gives_the_commands_anchored_positions(tmp_path):
    write_recording(tmp_path / "rec.csv")
    own = estimate(tmp_path)
    anchored = estimate(tmp_path, "--frame", "anchor:s2,s4,s1")
    ours = bodyschema.anchor_frame(own, origin=1, axis=3, plane=0)
    np.testing.assert_allclose(ours, anchored, atol=1e-7 * np.abs(own).max())
    assert np.allclose(ours[1], 0.0) and ours[3, 1] == pytest.approx(0.0, abs=1e-9)
    assert ours[3, 0] > 0 and ours[0, 1] > 0


def test_align_to_reference_gives_the_commands_aligned_positions(tmp_path):
    names, layout = write_recording(tmp_path / "rec.csv")
    with open(tmp_path / "truth.csv", "w") as out:
        out.write("sensor,x,y\n")
        for name, (x, y) in zip(names, layout):
            out.write("%s,%.17g,%.17g\n" % (name, x, y))
    own = estimate(tmp_path)
    aligned = estimate(tmp_path, "--frame", "align:" + str(tmp_path / "truth.csv"))
    fit = bodyschema.align_to_reference(own, layout, fit_scale=True)
    np.testing.assert_allclose(fit["positions"], aligned, atol=1e-7)
    assert fit["scale"] > 0 and isinstance(fit["mirrored"], bool)
    # the residual over the truth's RMS radius is the Procrustes error
    radius = np.sqrt(((layout - layout.mean(axis=0)) ** 2).sum(axis=1).mean())
    assert fit["rms_residual"] / radius == pytest.approx(
        bodyschema.procrustes_error(layout, own), rel=1e-9)
    # a few rows of the reference place every sensor
    some = bodyschema.align_to_reference(own, layout, rows=[0, 2, 4], fit_scale=True)
    assert some["positions"].shape == own.shape


def test_rows_that_fix_no_frame_are_value_errors():
    points = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="the plane sensor lies on the line"):
        bodyschema.anchor_frame(points, 0, 1, plane=2)
    with pytest.raises(ValueError, match="the axis sensor sits on the origin sensor"):
        bodyschema.anchor_frame(np.zeros((3, 2)), 0, 1)
    with pytest.raises(ValueError, match="lie on a line or a point"):
        bodyschema.align_to_reference(points, points[[0, 1, 2, 2]], rows=[0, 1, 2])
    with pytest.raises(ValueError, match="positions holds a NaN"):
        bodyschema.anchor_frame(np.full((3, 2), np.nan), 0, 1)


PYRAMIC = os.path.join(os.environ["BODYSCHEMA_SOURCE_DIR"], "examples", "pyramic")


def cli_positions(tmp_path, name, *arguments):
    out = tmp_path / name
    subprocess.run([CLI, "estimate", *arguments, "-o", str(out)], check=True, capture_output=True)
    return out


def test_arrival_times_give_the_commands_positions_both_models(tmp_path):
    times, names = bodyschema.read_arrivals(os.path.join(PYRAMIC, "arrivals.csv"))
    assert times.shape == (540, 48) and names[0] == "mic0"
    arrivals = os.path.join(PYRAMIC, "arrivals.csv")
    far = cli_positions(tmp_path, "far.csv", arrivals, "--format", "arrivals", "--model",
                        "far-field", "--speed", "345.08736", "--dim", "3")
    fit = bodyschema.estimate_arrivals(times, model="far-field", dim=3, speed=345.08736)
    np.testing.assert_allclose(fit["positions"], bodyschema.read_positions(str(far), names),
                               atol=1e-9)
    assert fit["events_used"] == 540 and fit["cells_rejected"] >= 0
    pairwise = cli_positions(tmp_path, "pairwise.csv", arrivals, "--format", "arrivals")
    mean = bodyschema.estimate_arrivals(times)
    np.testing.assert_allclose(mean["positions"], bodyschema.read_positions(str(pairwise), names),
                               atol=1e-7 * np.abs(mean["positions"]).max())
    assert mean["statistic"] in ("mean", "upper")


def test_exports_and_the_known_distance_are_the_commands(tmp_path):
    arrivals = os.path.join(PYRAMIC, "arrivals.csv")
    times, names = bodyschema.read_arrivals(arrivals)
    pairwise = bodyschema.estimate_arrivals(times)["positions"]
    scale = bodyschema.known_distance_scale(pairwise, 0, 1, 0.05)
    cli_urdf = cli_positions(tmp_path, "cli.urdf", arrivals, "--format", "arrivals",
                             "--known-distance", "mic0,mic1,0.05")
    # the CLI writes 9 significant digits: ours from its own numbers give its bytes
    csv = cli_positions(tmp_path, "cli.csv", arrivals, "--format", "arrivals",
                        "--known-distance", "mic0,mic1,0.05")
    scaled = bodyschema.read_positions(str(csv), names)
    np.testing.assert_allclose(scaled, pairwise * scale, atol=1e-9)
    bodyschema.write_positions(str(tmp_path / "ours.urdf"), names, scaled, units="m")
    assert (tmp_path / "ours.urdf").read_text() == cli_urdf.read_text()
    with pytest.raises(ValueError, match="urdf positions are in metres, but these are in TDOA"):
        bodyschema.write_positions(str(tmp_path / "x.urdf"), names, pairwise)
    with pytest.raises(ValueError, match=r"format jsn: must be csv, json, yaml, urdf or odas"):
        bodyschema.write_positions(str(tmp_path / "x.txt"), names, pairwise, format="jsn")


def test_bad_arrival_keywords_are_one_line_value_errors():
    times = np.full((3, 4), np.nan)
    with pytest.raises(ValueError,
                       match=r"^model far: must be pairwise, far-field, point-source or auto"):
        bodyschema.estimate_arrivals(times, model="far")
    with pytest.raises(ValueError, match=r"^speed: needs model=\"far-field\""):
        bodyschema.estimate_arrivals(times, speed=343.0)
    with pytest.raises(ValueError, match=r"^dim 4: must be 1, 2 or 3$"):
        bodyschema.estimate_arrivals(times, dim=4)
    with pytest.raises(ValueError, match=r"^statistic upper: not with model=\"far-field\""):
        bodyschema.estimate_arrivals(times, model="far-field", statistic="upper")
    with pytest.raises(ValueError, match="infinite"):
        bodyschema.estimate_arrivals(np.full((3, 4), np.inf))
    with pytest.raises(ValueError, match=r"^dim 1: model=\"point-source\" needs 2 or 3$"):
        bodyschema.estimate_arrivals(times, model="point-source", dim=1)


def test_point_sources_give_the_commands_positions_and_their_sources(tmp_path):
    # touches on a 0.2 m patch of 12 taxels, a 20 m/s surface wave, onsets to 0.2 ms
    rng = np.random.default_rng(3)
    taxels = rng.uniform(0.0, 0.2, (12, 2))
    touches = rng.uniform(0.0, 0.2, (60, 2))
    emitted = rng.uniform(0.0, 10.0, 60)
    times = emitted[:, None] + np.linalg.norm(touches[:, None, :] - taxels[None, :, :],
                                              axis=2) / 20.0
    times += rng.normal(0.0, 2e-4, times.shape)
    names = [f"t{i}" for i in range(12)]
    path = tmp_path / "touches.csv"
    with open(path, "w") as out:
        out.write(",".join(names) + "\n")
        for row in times:
            out.write(",".join(repr(float(t)) for t in row) + "\n")
    fit = bodyschema.estimate_arrivals(bodyschema.read_arrivals(str(path))[0],
                                       model="point-source", dim=2, speed=20.0)
    cli = cli_positions(tmp_path, "cli.csv", str(path), "--format", "arrivals", "--model",
                        "point-source", "--speed", "20")
    np.testing.assert_allclose(fit["positions"], bodyschema.read_positions(str(cli), names),
                               atol=1e-8)
    assert fit["sources"].shape == (60, 2) and not fit["source_far"].any()
    assert fit["emission_times"].shape == (60,)
    # in metres: the taxels' spread and the touches' times come back
    spread = lambda p: np.sqrt(((p - p.mean(0)) ** 2).sum(1).mean())
    assert abs(spread(fit["positions"]) / spread(taxels) - 1.0) < 0.05
    assert np.median(np.abs(fit["emission_times"] - emitted)) < 1e-3
    # model="auto" chooses the point sources, as the command does, and says why
    chosen = bodyschema.estimate_arrivals(bodyschema.read_arrivals(str(path))[0], model="auto",
                                          dim=2, speed=20.0)
    assert chosen["model"] == "point-source"
    assert chosen["model_choice"].startswith("point-source (the lower information criterion")
    np.testing.assert_array_equal(chosen["positions"], fit["positions"])
    cli = cli_positions(tmp_path, "auto.csv", str(path), "--format", "arrivals", "--model",
                        "auto", "--speed", "20")
    np.testing.assert_allclose(fit["positions"], bodyschema.read_positions(str(cli), names),
                               atol=1e-8)
