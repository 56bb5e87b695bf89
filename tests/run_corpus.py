#!/usr/bin/env python3
"""Run the hostile corpus against an installed lincoulomb, by subprocess, and tabulate the failures.

Every case of `hostile_cases.corpus()` runs with every command that loads its kind of design, as
``PYTHON -m lincoulomb ...`` in a fresh temporary directory, with a timeout and an address-space
limit (the permission cases without capabilities, through ``setpriv``, where that works). Each run is
judged against the corpus's contract (see `hostile_cases.judge`) and the failures are counted: exit 3,
tracebacks, hangs, wrong exit 0, multi-line stderr, key not named, raw control characters, files
written or lost, ... The classes that need a moment rather than an input (`hostile_cases.SCENARIOS`)
are tests of their own in test_hostile.py.

    python tests/run_corpus.py                                   # this interpreter's lincoulomb
    python tests/run_corpus.py --python /path/to/venv/bin/python # another installation
    python tests/run_corpus.py --class overflow --class size     # some classes only
    python tests/run_corpus.py --id name- --command check        # some cases, one command
    python tests/run_corpus.py --json results.json               # every run's details

Exit status: 0 when every run meets the contract, 1 otherwise.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path


def parse_args(argv=None):
    p = argparse.ArgumentParser(description="Run the hostile corpus by subprocess and tabulate the failures.")
    p.add_argument("--python", default=sys.executable, help="interpreter whose lincoulomb is tested "
                   "(default: this one)")
    p.add_argument("--designs", help="shipped designs to mutate (default: $HOSTILE_DESIGNS or ../base/designs)")
    p.add_argument("--jobs", type=int, default=2, help="parallel runs (default 2)")
    p.add_argument("--timeout", type=float, default=30.0, help="seconds before a run counts as a hang (30)")
    p.add_argument("--class", dest="classes", action="append", help="only this class (repeatable)")
    p.add_argument("--id", dest="ids", action="append", help="only cases whose id contains this (repeatable)")
    p.add_argument("--command", dest="commands", action="append", help="only this command (repeatable)")
    p.add_argument("--json", metavar="PATH", help="write every run's details as JSON")
    p.add_argument("--examples", type=int, default=1, help="examples printed per failure label (1)")
    p.add_argument("--progress", action="store_true", help="print one line per finished run")
    p.add_argument("--fork", action="store_true", help="run lincoulomb.cli.main in forked copies of this "
                   "interpreter instead of subprocesses (much faster; tests this interpreter's lincoulomb only)")
    return p.parse_args(argv)


def target_version(python):
    try:
        out = subprocess.run([python, "-c", "import lincoulomb, sys; print(lincoulomb.__version__, "
                              "lincoulomb.__file__, sys.version.split()[0])"],
                             capture_output=True, text=True, timeout=60)
        return out.stdout.strip() or out.stderr.strip().splitlines()[-1]
    except Exception as exc:  # noqa: BLE001
        return f"unknown ({exc})"


def run_one(hc, python, case, command, timeout, fork=False, unprivileged=None):
    root = Path(tempfile.mkdtemp(prefix="hostile-"))
    try:
        prep = hc.prepare(case, command, root)
        before = hc.snapshot(root)
        if case.unprivileged:
            result = hc.run_subprocess(python, prep, timeout=timeout, prefix=unprivileged)
        else:
            result = hc.run_forked(prep, timeout=timeout) if fork else hc.run_subprocess(python, prep, timeout=timeout)
        after = hc.snapshot(root)
        problems = hc.judge(case, command, result, before, after, prep)
        added = sorted(set(after) - set(before))
        removed = sorted(set(before) - set(after) | {k for k in set(before) & set(after) if before[k] != after[k]})
        return {"id": case.id, "class": case.cls, "kind": case.kind, "command": command, "argv": prep.argv,
                "expect": list(case.expect), "keys": list(case.keys), "suggest": case.suggest,
                "code": result.code, "timed_out": result.timed_out, "elapsed_s": round(result.elapsed, 2),
                "stderr": result.stderr[:3000], "stderr_lines": len(hc._stderr_lines(result.stderr)),
                "problems": problems, "added": added[:20], "removed": removed[:20], "note": case.note}
    finally:
        hc.remove_tree(root)                   # without recursion: a case's tree may be 1000 folders deep


def main(argv=None):
    args = parse_args(argv)
    if args.designs:
        os.environ["HOSTILE_DESIGNS"] = str(Path(args.designs).resolve())
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import hostile_cases as hc

    cases = hc.corpus()
    unprivileged = hc.unprivileged_prefix()
    if unprivileged is None:
        print("skipping the permission cases: cannot drop capabilities here (no setpriv, or not allowed)")
        cases = [c for c in cases if not c.unprivileged]
    runs = [(c, cmd) for c in cases for cmd in c.commands
            if (not args.classes or c.cls in args.classes) and (not args.ids or any(i in c.id for i in args.ids))
            and (not args.commands or cmd in args.commands)]
    if args.fork:
        args.python = sys.executable
        args.jobs = 1                      # forking from several threads is unsafe
        import lincoulomb.cli  # noqa: F401 - imported once, before forking
    print(f"lincoulomb under test: {target_version(args.python)}{' (forked in process)' if args.fork else ''}")
    print(f"designs: {hc.DESIGNS}")
    print(f"{len(runs)} runs of {len({c.id for c, _ in runs})} cases, {args.jobs} at a time, timeout {args.timeout:g} s")
    start = time.monotonic()
    results = []
    def done(k, r):
        results.append(r)
        if args.progress:
            print(f"[{k}/{len(runs)}] {r['id']} {r['command']}: exit {r['code']} "
                  f"{'ok' if not r['problems'] else ', '.join(r['problems'])}", flush=True)

    if args.fork:                          # fork from the main thread only
        for k, (c, cmd) in enumerate(runs, 1):
            done(k, run_one(hc, args.python, c, cmd, args.timeout, True, unprivileged))
    else:
        with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            futures = [pool.submit(run_one, hc, args.python, c, cmd, args.timeout, False, unprivileged)
                       for c, cmd in runs]
            for k, f in enumerate(futures, 1):
                done(k, f.result())
    elapsed = time.monotonic() - start

    failed = [r for r in results if r["problems"]]
    by_label = defaultdict(list)
    for r in failed:
        for p in dict.fromkeys(r["problems"]):
            by_label[p].append(r)
    print(f"\n{len(results) - len(failed)} of {len(results)} runs meet the contract; {len(failed)} fail "
          f"({len({r['id'] for r in failed})} of {len({r['id'] for r in results})} cases) in {elapsed:.0f} s\n")
    print("| failure | runs | cases | example (case [command]: what happened) |")
    print("|---|---|---|---|")
    for label, desc in hc.LABELS.items():
        rs = by_label.get(label, [])
        if not rs:
            print(f"| {desc} | 0 | 0 | |")
            continue
        for r in rs[:args.examples]:
            err = r["stderr"].strip().splitlines()
            first = (err[-1] if err else "(no stderr)")[:160].replace("|", "\\|")
            ex = f"`{r['id']}` [{r['command']}]: exit {r['code']}, {r['stderr_lines']} stderr line(s): {first}"
            print(f"| {desc} | {len(rs)} | {len({x['id'] for x in rs})} | {ex} |")
            desc = ""
    classes = sorted({r["class"] for r in results}, key=list(hc.CLASSES).index)
    labels = [lb for lb in hc.LABELS if lb in by_label]
    if labels:
        short = {lb: lb.replace("wrong-exit-", "exit").replace("-stderr", "").replace("files-", "")[:12]
                 for lb in labels}
        print("\nfailing runs by class (columns: " + ", ".join(f"{short[lb]} = {lb}" for lb in labels) + ")\n")
        print("| class | runs | fail | " + " | ".join(short[lb] for lb in labels) + " |")
        print("|---|---|---|" + "---|" * len(labels))
        for cls in classes:
            rs = [r for r in results if r["class"] == cls]
            counts = Counter(p for r in rs for p in dict.fromkeys(r["problems"]))
            print(f"| {cls} | {len(rs)} | {sum(1 for r in rs if r['problems'])} | "
                  + " | ".join(str(counts.get(lb, 0) or "") for lb in labels) + " |")
    codes = Counter(("hang" if r["timed_out"] else r["code"]) for r in results)
    print("\nexit codes: " + ", ".join(f"{k}: {v}" for k, v in sorted(codes.items(), key=str)))
    if args.json:
        Path(args.json).write_text(json.dumps({"target": target_version(args.python), "elapsed_s": elapsed,
                                               "results": results}, indent=1, ensure_ascii=False))
        print(f"details in {args.json}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
