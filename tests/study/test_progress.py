"""The progress bar text: counts, rate and ETA."""

import io

from tennis.study.progress import Progress, progress_line


def test_line_counts_rate_and_eta():
    line = progress_line(total=10, done=3, failed=1, elapsed_s=8.0, finished_now=4, width=10)
    assert line == "[####------] 3 done, 1 failed, 6 left | 30.0 runs/min | ETA 0:00:12"
    assert progress_line(total=5, done=0, failed=0, elapsed_s=1.0, finished_now=0, width=5).endswith(
        "0 done, 0 failed, 5 left | -- runs/min | ETA --:--:--")
    assert progress_line(total=2, done=2, failed=0, elapsed_s=1.0, finished_now=0, width=2).endswith("ETA 0:00:00")
    assert "ETA 1:23:20" in progress_line(total=5000, done=0, failed=0, elapsed_s=1.0, finished_now=1)


def test_plain_stream_prints_start_and_end():
    stream = io.StringIO()
    bar = Progress(3, done=1, stream=stream, interval_s=3600)
    bar.update("done")
    bar.update("failed")
    bar.close()
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("[") and "1 done, 0 failed, 2 left" in lines[0]
    assert "2 done, 1 failed, 0 left" in lines[-1]
    assert len(lines) == 2
    silent = io.StringIO()
    Progress(3, stream=silent, enabled=False).close()
    assert silent.getvalue() == ""
