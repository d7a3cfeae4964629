# bench/stream.py (what it reports of a streamed estimate, against the binary) and the
# bad options of it and of bench/parts.py.
import os
import subprocess
import sys

SOURCE = os.environ["BODYSCHEMA_SOURCE_DIR"]
CLI = os.environ["BODYSCHEMA_CLI"]


def bench(*args, cwd):
    return subprocess.run([sys.executable, os.path.join(SOURCE, "bench", *args[:1])] +
                          list(args[1:]), capture_output=True, text=True, cwd=cwd)


def test_stream_reports_each_binary_and_whether_its_positions_are_the_firsts(tmp_path):
    recording, truth = tmp_path / "r.csv", tmp_path / "t.csv"
    made = bench("synthetic_skin.py", str(recording), str(truth), "--side", "8", "--rows", "600",
                 cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    run = bench("stream.py", str(recording), CLI, CLI, "--truth", str(truth),
                "--estimate-args", "--method similarity", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[0] == f"{recording}: 600 rows at 50 Hz (12.0 s of recording)"
    rows = [line.split(" | ") for line in lines[3:]]
    assert len(rows) == 2
    for cells in rows:
        assert 0.0 <= float(cells[5]) <= 1.0  # the summary's Procrustes error
        assert float(cells[2]) > 0 and float(cells[4]) > 0  # rows a second, peak MB
        assert cells[7] == "yes |"  # the same binary: the same positions
    # the positions went to a temporary folder, not the working one
    assert sorted(os.listdir(tmp_path)) == ["r.csv", "t.csv"]


def test_a_failed_estimate_is_named_with_its_message(tmp_path):
    recording = tmp_path / "r.csv"
    recording.write_text("t,a,b\n0,1,2\n0.02,2,3\n")
    run = bench("stream.py", str(recording), CLI, "--estimate-args", "--method nope",
                cwd=tmp_path)
    assert run.returncode == 1
    assert "option --method nope: must be paper, robust, similarity or fused" in run.stderr


def test_a_rate_or_a_time_column_it_cannot_use_is_named(tmp_path):
    recording = tmp_path / "r.csv"
    recording.write_text("a,b\nx,2\n1,3\n")
    no_time = bench("stream.py", str(recording), CLI, cwd=tmp_path)
    assert no_time.returncode == 1
    assert f"{recording}:2: the first column is not a time; give --rate" in no_time.stderr
    zero = bench("stream.py", str(recording), CLI, "--rate", "0", cwd=tmp_path)
    assert zero.returncode == 2
    assert "--rate 0.0: must be above 0" in zero.stderr


def test_parts_refuses_steps_below_one(tmp_path):
    run = bench("parts.py", CLI, "--steps", "0", "--work", str(tmp_path), cwd=tmp_path)
    assert run.returncode == 2
    assert "--steps 0: must be 1 or more" in run.stderr
    assert os.listdir(tmp_path) == []  # nothing simulated
