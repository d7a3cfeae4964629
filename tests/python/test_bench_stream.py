# bench/stream.py: what it reports of a streamed estimate, against the binary.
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
