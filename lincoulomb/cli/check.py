"""``lincoulomb check DESIGN.toml|DIR [...] [--json] [--junit FILE]``: the requirements gate.

One design file: the full stability summary of a two-craft design (or the
verdicts of a three-craft or barycenter design). Several, or a folder (every
``*.toml`` below it, `lincoulomb.design.gate.walk`): one line per entry, judged,
skipped or unreadable, and a count. The exit status is the worst of them: 0 every
requirement holds, 1 one fails (or a simulation does), 2 bad input (an entry that
cannot be read included).
"""

from ..core.errors import ParameterError
from ..core.fmt import num, symbols, verdict
from ..core.output import dumps, write_owned_file
from ..core.text import one_line
from ..report.junit import MARKER, junit_xml
from .common import jobs_count, progress_bar

NAME = "check"


def add_parser(sub):
    p = sub.add_parser(NAME, help="check designs against their requirements (a CI gate)",
                       description="Routh-Hurwitz conditions, closed-loop poles, damping, margins and settling "
                                   "of two-craft designs (and the verdicts of three-craft and barycenter designs), "
                                   "checked against [requirements]. Folders are searched for *.toml: a link to a "
                                   "folder is followed, every folder walked once; hidden folders, virtualenvs and "
                                   "TOML files that are no design (none of the top-level keys a design kind reads) "
                                   "are SKIPPED lines; anything below that cannot be read as a design (a folder "
                                   "that cannot be listed, a dangling link, a pipe, a device) is an ERROR line. "
                                   "The exit status is the worst entry's: 0 all hold, 1 a requirement or "
                                   "simulation fails, 2 bad input or an entry that cannot be read.")
    p.add_argument("designs", nargs="+", metavar="DESIGN", help="design files (TOML) or folders of them")
    p.add_argument("--json", action="store_true", help="print JSON: one object for one design file, else a list")
    p.add_argument("--junit", metavar="FILE", help="also write JUnit XML (one testcase per requirement)")
    p.add_argument("--quiet", action="store_true", help="no progress bar over several designs")
    p.add_argument("-j", "--jobs", type=jobs_count, default=1, metavar="N",
                   help="judge the designs in N worker processes (0: one per core); the output, exit status and "
                        "JUnit file are those of a serial run")
    p.set_defaults(run=run)


def render_text(evaluation, stream=None):
    """The terminal summary of the `Evaluation` of a two-craft design (Unicode symbols where the stream can show
    them)."""
    sym = symbols(stream)
    none = sym["none"]
    d = evaluation.to_dict()
    q1, q2 = d["reference_charges_C"]
    lines = [f"design {d['design']}: {evaluation.design.law.describe(sym)}",
             f"  Q_ref = {d['reference_charge_product_C2'] * 1e12:.6g} {sym['uC2']}, "
             f"q1 = {q1 * 1e6:.5g} {sym['uC']}, q2 = {q2 * 1e6:.5g} {sym['uC']}",
             "  characteristic polynomial (nd): " + " ".join(f"{c:+.6g}" for c in d["characteristic_polynomial_nd"]),
             f"  Routh-Hurwitz: {d['routh_hurwitz']['verdict']}; conditions "
             + ", ".join(d["routh_hurwitz"]["reduced_conditions"] or d["routh_hurwitz"]["conditions"]),
             "  poles (nd)                damping   wn (nd)   wn (rad/s)"]
    for m in d["modes"]:
        re, im = m["pole_nd"]
        lines.append(f"    {re:+9.5f} {im:+9.5f}j   {m['damping']:7.4f}   {m['natural_frequency_nd']:7.4f}"
                     f"   {m['natural_frequency_rad_s']:.4e}")
    for u in d["uncontrollable_modes"]:
        lines.append(f"    {u['pole_nd'][0]:+9.5f} {u['pole_nd'][1]:+9.5f}j   uncontrollable: {sym['theta']}, "
                     f"{u['frequency_rad_s']:.4e} rad/s")
    lines.append(f"  slowest decay {d['min_decay_rate_nd']:.4g} {sym['Omega']}; settling (2 %) {sym['dL']} "
                 f"{num(d['settling_orbits_dL'], none=none)} orbits, {sym['psi']} "
                 f"{num(d['settling_orbits_psi'], none=none)} orbits")
    if d["margins_defined"]:
        lines.append(f"  gain margin {num(d['gain_margin_db'], none=none)} dB ({d['margins_note']}), phase margin "
                     f"{num(d['phase_margin_deg'], none=none)}{sym['deg']}")
    else:
        lines.append(f"  {d['margins_note']}")
    actuator = evaluation.analysis.actuator
    if actuator is not None:
        from ..actuator.analysis import actuator_rows

        lines.append("  actuator:")
        lines += [f"    {name}: {value}" for name, value in actuator_rows(actuator.check, sym)]
    width = max([24] + [len(r.name) for r in evaluation.requirements])
    lines.append(f"  {'requirement':<{width + 2}} {'value':<12} {'limit':<12} result")
    for r in evaluation.requirements:
        lines.append(f"    {r.name:<{width}} {num(r.value, none=none):<12} {num(r.limit, none=none):<12} "
                     f"{verdict(r.passed)}")
    failures = evaluation.failures
    lines.append("FAILED: " + "; ".join(f"{r.name} ({r.detail or num(r.value, none=none)})" for r in failures)
                 if failures else "PASSED")
    return "\n".join(lines)


def summary_line(entry, stream=None):
    """One line per entry: status, name (or path), kind and why it fails or was skipped."""
    none = symbols(stream)["none"]
    label = one_line(entry.name or entry.path)
    if entry.error is not None:
        # A design file's error begins with the file's path: the line names it once.
        return f"ERROR   {label}: {one_line(entry.error).removeprefix(label + ': ')}"
    if entry.skipped is not None:
        return f"SKIPPED {label}: {one_line(entry.skipped)}"
    if entry.failure is not None:
        return f"FAILED  {label} ({entry.kind}): simulation failed: {one_line(entry.failure)}"
    failed = [f"{r.name} ({r.detail or num(r.value, none=none)})" for r in entry.requirements if not r.passed]
    held = sum(r.passed for r in entry.requirements)
    if failed:
        return f"FAILED  {label} ({entry.kind}): " + one_line("; ".join(failed))
    return f"PASSED  {label} ({entry.kind}): {held} requirement{'s' if held != 1 else ''} hold"


def count_line(entries):
    """The last line over several entries: designs judged by outcome, and what was skipped."""
    judged = [e for e in entries if e.skipped is None]
    counts = [sum(e.status == k for e in judged) for k in (0, 1, 2)]
    line = f"{len(judged)} design(s): {counts[0]} passed, {counts[1]} failed, {counts[2]} bad input"
    skipped = len(entries) - len(judged)
    if skipped:
        line += f"; {skipped} skipped (not designs, hidden folders, virtualenvs, folders reached twice)"
    return line


def run(args):
    import sys
    from pathlib import Path

    from ..design.gate import gate_status, judge, walk

    if args.junit is not None and not args.junit.strip():
        raise ParameterError("--junit", "is empty; give a file name")
    single = len(args.designs) == 1 and not Path(args.designs[0]).is_dir()
    walked = walk(args.designs)
    total = sum(f.error is None and f.note is None for _, found in walked for f in found)
    bar = progress_bar(args, total, NAME) if total > 1 else None
    entries = judge(walked, progress=None if bar is None else (lambda path: bar(Path(path).name)), jobs=args.jobs)
    if bar is not None:
        bar.close()
    status = gate_status(entries)
    if args.junit is not None:
        write_owned_file(args.junit, junit_xml(entries).encode("utf-8"), MARKER, option="--junit")
    if single:
        return _single(args, entries[0], status)
    if args.json:
        print(dumps([e.to_dict() for e in entries]))
    else:
        for entry in entries:
            print(summary_line(entry))
        print(count_line(entries), file=sys.stderr if status else sys.stdout)
    return status


def _single(args, entry, status):
    """The output of ``check`` on one design file."""
    import sys

    if entry.error is not None:
        print(f"lincoulomb {NAME}: error: {one_line(entry.error)}", file=sys.stderr)
        return status
    if entry.failure is not None:
        print(f"lincoulomb {NAME}: simulation failed: {one_line(entry.failure)}", file=sys.stderr)
        return status
    if args.json:
        print(dumps(entry.evaluation.to_dict()))
    elif entry.kind == "tether":
        print(render_text(entry.evaluation))
    else:
        print(summary_line(entry))
    return status
