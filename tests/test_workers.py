"""Many designs at once: ``check -j N`` and ``report -j N`` give what a serial run gives, a worker that dies
fails only its own design, and the JUnit file says where the time went."""

import re
import subprocess
import sys
import textwrap
import time
import xml.etree.ElementTree as ET

import pytest

from lincoulomb.core.timing import ledger, timed

from conftest import DESIGNS, ROOT
from test_gate import gate_folder


def lincoulomb(*args, cwd):
    return subprocess.run([sys.executable, "-m", "lincoulomb", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


def without_times(path):
    """The JUnit text with its time and timestamp attributes removed (they differ between any two runs)."""
    return re.sub(r' (time|timestamp)="[^"]*"', "", path.read_text())


@pytest.fixture
def mixed(tmp_path):
    """A folder of a passing, a failing and a malformed design, a TOML file that is no design and a
    hidden folder."""
    folder = gate_folder(tmp_path)
    (folder / "pyproject.toml").write_text('[project]\nname = "x"\n')
    (folder / ".git").mkdir()
    (folder / "d-held.toml").write_text((DESIGNS / "hogan2010-circular.toml").read_text())
    return folder


def test_check_in_workers_prints_exits_and_writes_junit_as_a_serial_run(tmp_path, mixed):
    serial = lincoulomb("check", str(mixed), "--junit", str(tmp_path / "serial.xml"), cwd=tmp_path)
    parallel = lincoulomb("check", str(mixed), "-j", "2", "--junit", str(tmp_path / "parallel.xml"), cwd=tmp_path)
    assert serial.returncode == parallel.returncode == 2
    assert parallel.stdout == serial.stdout and len(serial.stdout.splitlines()) == 6
    assert parallel.stderr.splitlines()[-1] == serial.stderr.splitlines()[-1]
    assert without_times(tmp_path / "parallel.xml") == without_times(tmp_path / "serial.xml")
    json_serial = lincoulomb("check", str(mixed), "--json", cwd=tmp_path)
    json_parallel = lincoulomb("check", str(mixed), "--json", "-j", "0", cwd=tmp_path)
    assert json_parallel.stdout == json_serial.stdout and json_parallel.returncode == 2


def test_a_worker_that_dies_fails_its_design_and_the_others_keep_their_verdicts(tmp_path, mixed):
    (mixed / "crash.toml").write_text((mixed / "a-passing.toml").read_text().replace('"passing"', '"crash"'))
    script = tmp_path / "gate.py"
    script.write_text(textwrap.dedent("""
        import json, os, signal, sys
        from pathlib import Path
        from lincoulomb.design.gate import Found, judge, judge_in_parallel, walk, _judge_detached

        def work(found):
            if found.path.name == "crash.toml":
                os.kill(os.getpid(), signal.SIGKILL)        # as the kernel ends a process that crashed
            return _judge_detached(found)

        if __name__ == "__main__":
            items = [f for _, found in walk([sys.argv[1]]) for f in found]
            serial = judge(walk([sys.argv[1]]))
            parallel = judge_in_parallel(items, 2, work=work)
            print(json.dumps([[e.path, e.status, e.failure, [r.to_dict() for r in e.requirements]]
                              for e in (serial, parallel) for e in e]))
    """))
    done = subprocess.run([sys.executable, str(script), str(mixed)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    import json

    rows = json.loads(done.stdout)
    serial, parallel = rows[:len(rows) // 2], rows[len(rows) // 2:]
    assert [r[0] for r in parallel] == [r[0] for r in serial]
    for before, after in zip(serial, parallel):
        if before[0].endswith("crash.toml"):
            assert before[1] == 0 and after[1] == 1 and "worker process" in after[2] and after[3] == []
        else:
            assert after == before


def test_junit_times_add_up_and_each_suite_says_when_it_ran(tmp_path, mixed):
    junit = tmp_path / "results.xml"
    start = time.time()
    lincoulomb("check", str(mixed), "--junit", str(junit), cwd=tmp_path)
    root = ET.parse(junit).getroot()
    suites = root.findall("testsuite")
    assert len(suites) == 6
    for suite in suites:
        cases = [float(c.get("time")) for c in suite.findall("testcase")]
        assert all(t >= 0 for t in cases)
        assert sum(cases) == pytest.approx(float(suite.get("time")), abs=1e-3 * len(cases) + 1e-9)
        stamp = suite.get("timestamp")
        assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d", stamp)
        assert time.mktime(time.strptime(stamp, "%Y-%m-%dT%H:%M:%S")) >= int(start) - 1
    judged = [s for s in suites if s.find("testcase/failure") is not None or int(s.get("tests")) > 1]
    assert judged and all(float(s.get("time")) > 0 for s in judged)
    assert float(root.get("time")) == pytest.approx(sum(float(s.get("time")) for s in suites), abs=1e-2)


def test_the_timed_analyses_of_an_evaluation_add_up_to_at_most_its_time(paper_design):
    from lincoulomb.design import evaluate

    evaluation = evaluate(paper_design)
    assert {"check", "linear", "nonlinear"} <= set(evaluation.timings)
    assert all(s >= 0 for s in evaluation.timings.values())
    assert sum(evaluation.timings.values()) <= evaluation.seconds
    assert {r.analysis.split(".")[0] for r in evaluation.requirements} <= set(evaluation.timings)


def test_a_nested_timer_is_not_counted_twice():
    outer = time.perf_counter()
    with ledger() as seconds:
        with timed("outer"):
            time.sleep(0.01)
            with timed("inner"):
                time.sleep(0.01)
    total = time.perf_counter() - outer
    assert set(seconds) == {"outer", "inner"}
    assert seconds["outer"] + seconds["inner"] <= total
    with timed("nothing open"):                          # outside a ledger a timer records nothing, anywhere
        pass
    assert "nothing open" not in seconds


@pytest.mark.slow
def test_report_in_workers_writes_the_files_a_serial_run_writes(tmp_path, monkeypatch):
    from lincoulomb.cli.report import SECONDS_NOTE
    from lincoulomb.core.workers import expected_seconds

    monkeypatch.setenv("LINCOULOMB_CACHE_DIR", str(tmp_path / "cache"))    # this test's own notes
    designs = [str(DESIGNS / "natarajan2006.toml"), str(DESIGNS / "schaub-kim-table1.toml")]
    (tmp_path / "serial").mkdir()
    (tmp_path / "parallel").mkdir()
    serial = lincoulomb("report", *designs, "--quiet", cwd=tmp_path / "serial")
    noted = expected_seconds(SECONDS_NOTE, designs)
    assert all(0 < s < 600 for s in noted), noted                # a serial run notes its seconds too
    parallel = lincoulomb("report", *designs, "--quiet", "-j", "2", cwd=tmp_path / "parallel")
    assert expected_seconds(SECONDS_NOTE, designs) != noted      # and the parallel run its own
    assert serial.returncode == parallel.returncode == 0, parallel.stderr
    assert parallel.stdout.replace("parallel", "serial") == serial.stdout
    files = sorted(p.relative_to(tmp_path / "serial") for p in (tmp_path / "serial").rglob("*") if p.is_file())
    assert len(files) > 10
    for name in files:
        assert (tmp_path / "parallel" / name).read_bytes() == (tmp_path / "serial" / name).read_bytes(), name


@pytest.mark.parametrize("command", ["check", "report"])
def test_a_bad_job_count_is_exit_2_naming_the_flag(tmp_path, command):
    done = lincoulomb(command, str(DESIGNS / "natarajan2006.toml"), "-j", "-3", cwd=tmp_path)
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "-j" in done.stderr


@pytest.mark.slow
def test_check_in_workers_agrees_with_serial_on_the_shipped_designs(tmp_path):
    serial = lincoulomb("check", str(DESIGNS), "--json", cwd=ROOT)
    parallel = lincoulomb("check", str(DESIGNS), "--json", "-j", "2", cwd=ROOT)
    assert parallel.returncode == serial.returncode == 1
    assert parallel.stdout == serial.stdout


def _stamped(x):
    """``x`` and when a worker ran it (the monotonic clock is the machine's, the same in every process)."""
    return x, time.monotonic_ns()


def test_the_workers_take_the_longest_job_first_and_return_results_in_order():
    import math

    from lincoulomb.core.workers import run_in_workers

    results = run_in_workers(_stamped, ["a", "b", "c", "d"], 1, cost=[0.5, math.inf, 0.1, 3.0])
    assert [x for x, _ in results] == ["a", "b", "c", "d"]
    started = sorted(range(4), key=lambda k: results[k][1])
    assert started == [1, 3, 0, 2]                  # one worker: the order it was given the jobs in


def test_workers_that_finish_leave_no_resource_behind(tmp_path):
    # a job that keeps a semaphore (as tqdm's lock or a library does): terminated workers would leak it
    script = tmp_path / "jobs.py"
    script.write_text(textwrap.dedent("""
        import multiprocessing
        from lincoulomb.core.workers import run_in_workers

        KEPT = []

        def work(x):
            KEPT.append(multiprocessing.get_context("spawn").Lock())
            return 2 * x

        if __name__ == "__main__":
            print(run_in_workers(work, [1, 2, 3], 2))
    """))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert out.returncode == 0 and out.stdout == "[2, 4, 6]\n"
    assert "leaked" not in out.stderr and out.stderr == "", out.stderr


def test_a_worker_that_does_not_exit_after_the_last_job_is_terminated(tmp_path):
    # a job that leaves a thread running: the idle worker cannot exit, and the run must not wait for it
    script = tmp_path / "jobs.py"
    script.write_text(textwrap.dedent("""
        import threading, time
        import lincoulomb.core.workers as workers

        def work(x):
            threading.Thread(target=time.sleep, args=(120,)).start()
            return x + 1

        if __name__ == "__main__":
            workers.EXIT_SECONDS = 1.0
            start = time.monotonic()
            print(workers.run_in_workers(work, [1, 2], 2), time.monotonic() - start < 60)
    """))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert (out.returncode, out.stdout) == (0, "[2, 3] True\n"), out.stderr
