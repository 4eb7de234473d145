#!/usr/bin/python3
"""Mutation testing of the C++ library: does the test suite notice a planted bug?

Reads a list of mutants (tests/mutants.txt; format below), and for each one: replaces its
original text in its source file by the mutated text, rebuilds the test binaries incrementally
(cdcr_tests, cdcr_tuning_tests and what they need), runs the GoogleTest suite (the mutant's own test filter
first, then the rest, stopping at the first failure), and restores the file, always (also
on Ctrl-C or a crash of the build). A mutant is *killed* when a test fails, crashes or times
out, *survived* when the whole suite passes. At the end it prints the table and the kill
ratio, and writes it to <build>/mutate/report.md.

A mutant whose original text is missing from its file, or occurs more than once, is refused
before anything is built: the list must say exactly which line it changes, so that it stays
honest while the code moves.

List format (tests/mutants.txt): blocks separated by blank lines, `#` lines are comments.

    ## <id>: <what the bug is>
    file: <source path, relative to the repository>
    - <original text>          (several `-` lines: a multi-line original)
    + <mutated text>           (several `+` lines likewise; a bare `+` is an empty line)
    tests: <gtest filter>      (optional: the tests most likely to kill it, run first)
    equivalent: <why no test can notice it>   (optional: an accepted survivor)

The text after "- " / "+ " is taken literally (leading spaces included after the one
separating space) and must match a substring of the file.

Usage: scripts/mutate.py [--list FILE] [--build DIR] [--jobs N] [--only GLOB] [--check] [--no-fail-fast]
  --check    only validate the list (every original present exactly once); no build
  --only     run the mutants whose id matches one of these comma-separated globs (e.g. 'metrics.*')
  --jobs     parallel test shards per mutant (default 2) and build jobs
  --no-fail-fast  run each mutant's whole filter and name every test it fails (slower)
Exit status: 0 when every mutant is killed or accepted as equivalent, 1 when some survived
or failed to build, 2 for a bad list or a suite that fails before any mutation.
"""

import argparse
import fnmatch
import json
import os
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Mutant:
    def __init__(self, ident, what, line):
        self.id, self.what, self.line = ident, what, line
        self.file = None
        self.original, self.mutated = [], []
        self.tests = None
        self.equivalent = None
        # Results
        self.status = "not run"
        self.detail = ""
        self.seconds = 0.0

    @property
    def original_text(self):
        return "\n".join(self.original)

    @property
    def mutated_text(self):
        return "\n".join(self.mutated)


def parse_list(path):
    mutants, errors = [], []
    current = None
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if line.startswith("## "):
                head = line[3:]
                ident, _, what = head.partition(":")
                current = Mutant(ident.strip(), what.strip(), number)
                mutants.append(current)
                continue
            if not line.strip() or line.startswith("#"):
                continue
            if current is None:
                errors.append(f"{path}:{number}: text before the first '## id: description' line")
                continue
            if line.startswith("file:"):
                current.file = line[5:].strip()
            elif line == "-" or line.startswith("- "):
                current.original.append(line[2:])
            elif line == "+" or line.startswith("+ "):
                current.mutated.append(line[2:])
            elif line.startswith("tests:"):
                current.tests = line[6:].strip()
            elif line.startswith("equivalent:"):
                current.equivalent = line[11:].strip()
            else:
                errors.append(f"{path}:{number}: unrecognised line: {line!r}")
    seen = set()
    for m in mutants:
        where = f"{path}:{m.line}: {m.id}"
        if not m.id or " " in m.id:
            errors.append(f"{where}: the id must be one word")
        if m.id in seen:
            errors.append(f"{where}: the id is used twice")
        seen.add(m.id)
        if not m.file:
            errors.append(f"{where}: no 'file:' line")
        if not m.original or not m.original_text.strip():
            errors.append(f"{where}: no original text ('- ' lines)")
        if not m.mutated:
            errors.append(f"{where}: no mutated text ('+ ' lines)")
        if m.original_text == m.mutated_text:
            errors.append(f"{where}: the mutated text equals the original")
    return mutants, errors


def check_sources(mutants, list_path):
    """The refusals: a file that does not exist, an original that is missing or not unique."""
    errors = []
    for m in mutants:
        where = f"{list_path}:{m.line}: {m.id}"
        path = os.path.join(ROOT, m.file or "")
        if not m.file or not os.path.isfile(path):
            errors.append(f"{where}: no such file {m.file!r}")
            continue
        with open(path, encoding="utf-8") as f:
            text = f.read()
        count = text.count(m.original_text)
        if count == 0:
            errors.append(f"{where}: original text not found in {m.file}: {m.original_text!r}")
        elif count > 1:
            errors.append(f"{where}: original text occurs {count} times in {m.file} (make it unique): {m.original_text!r}")
    return errors


class Interrupted(Exception):
    pass


def on_signal(signum, frame):
    raise Interrupted(signal.Signals(signum).name)


def run(cmd, timeout, log):
    """Runs cmd in its own process group; returns (returncode or None on timeout, seconds)."""
    start = time.monotonic()
    with open(log, "w") as out:
        p = subprocess.Popen(cmd, cwd=ROOT, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            rc = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            rc = None
        except BaseException:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            raise
    return rc, time.monotonic() - start


# The GoogleTest executables of the suite (the tuning tests are their own, tests/CMakeLists.txt).
TEST_BINARIES = ("cdcr_tests", "cdcr_tuning_tests")


def build(args, log, timeout=None):
    """Builds the test executables; `timeout` [s] bounds a mutant's rebuild (--build-timeout),
    the first (a whole build of the folder) and the last are not bounded."""
    cmd = ["cmake", "--build", args.build, f"-j{args.jobs}", "--target", *TEST_BINARIES]
    rc, _ = run(cmd, timeout, log)
    return rc == 0


def first_failure(log):
    with open(log, errors="replace") as f:
        for line in f:
            if line.startswith("[  FAILED  ] ") and "listed below" not in line:
                return line[13:].split(" (")[0].split(",")[0].strip()
    return ""


def all_failures(log):
    with open(log, errors="replace") as f:
        return [line[13:].split(" (")[0].split(",")[0].strip() for line in f
                if line.startswith("[  FAILED  ] ") and "listed below" not in line and " FAILED TEST" not in line]


def list_tests(args):
    """Full names of the suite's tests (Suite.Test, with any parameter prefix/suffix)."""
    out = "".join(subprocess.run([os.path.join(args.build, "bin", b), "--gtest_list_tests"], cwd=ROOT,
                                 capture_output=True, text=True, check=True).stdout for b in TEST_BINARIES)
    names, suite = [], ""
    for line in out.splitlines():
        if not line.strip() or line.startswith("Running main"):
            continue
        if not line.startswith(" "):
            suite = line.split()[0]
        else:
            names.append(suite + line.split()[0])
    return names


def check_filters(mutants, names, list_path):
    """Every `tests:` pattern must select some test: a misspelt filter would silently test nothing first."""
    errors = []
    for m in mutants:
        if not m.tests:
            continue
        if "-" in m.tests:
            errors.append(f"{list_path}:{m.line}: {m.id}: `tests:` takes positive patterns only")
        for pattern in m.tests.split(":"):
            if not any(fnmatch.fnmatchcase(n, pattern) for n in names):
                errors.append(f"{list_path}:{m.line}: {m.id}: the test pattern {pattern!r} matches no test")
    return errors


def run_tests(args, gtest_filter, timeout, tag):
    """Runs the suite (filtered) in args.jobs shards at once, stopping at the first failure.
    Returns (status, detail): status 'pass', 'fail', 'crash' or 'timeout'."""
    procs = []
    for binary, shard in ((os.path.join(args.build, "bin", b), k) for b in TEST_BINARIES for k in range(args.jobs)):
        log = os.path.join(args.work, f"{tag}.{os.path.basename(binary)}.shard{shard}.log")
        env = dict(os.environ, GTEST_TOTAL_SHARDS=str(args.jobs), GTEST_SHARD_INDEX=str(shard))
        out = open(log, "w")
        flags = [] if args.no_fail_fast else ["--gtest_fail_fast"]
        p = subprocess.Popen([binary, *flags, f"--gtest_filter={gtest_filter}", "--gtest_brief=1"],
                             cwd=ROOT, stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        procs.append((p, out, log))
    deadline = time.monotonic() + timeout
    status, detail, failed = "pass", "", []
    try:
        pending = list(procs)
        while pending:
            for item in list(pending):
                p, out, log = item
                rc = p.poll()
                if rc is None:
                    continue
                pending.remove(item)
                out.close()
                if rc != 0:
                    failed += all_failures(log)
                if rc != 0 and status == "pass":
                    status = "fail" if rc == 1 else "crash"
                    detail = first_failure(log) or (f"exit {rc}" if rc > 0 else f"signal {-rc}")
            if status != "pass" and not args.no_fail_fast:
                break
            if time.monotonic() > deadline:
                status, detail = "timeout", f"no result after {timeout:.0f} s"
                break
            time.sleep(0.05)
    finally:
        for p, out, _ in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
            out.close()
    if args.no_fail_fast and len(failed) > 1:
        detail = f"{len(failed)} tests failed: " + ", ".join(sorted(set(failed)))
    return status, detail


def journal_path(args):
    return os.path.join(args.work, "restore.json")


def restore_from_journal(args):
    """A previous run killed hard (SIGKILL, power) may have left a file mutated."""
    j = journal_path(args)
    if not os.path.exists(j):
        return
    with open(j) as f:
        entry = json.load(f)
    shutil.copyfile(entry["backup"], os.path.join(ROOT, entry["file"]))
    os.remove(j)
    print(f"mutate: restored {entry['file']} left mutated by an interrupted run", file=sys.stderr)


def apply_and_test(args, m, baseline_seconds):
    path = os.path.join(ROOT, m.file)
    with open(path, encoding="utf-8") as f:
        original = f.read()
    backup = os.path.join(args.work, "backup")
    with open(backup, "w", encoding="utf-8") as f:
        f.write(original)
    with open(journal_path(args), "w") as f:
        json.dump({"file": m.file, "backup": backup}, f)
    start = time.monotonic()
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(original.replace(m.original_text, m.mutated_text, 1))
        log = os.path.join(args.work, f"{m.id}.build.log")
        if not build(args, log, args.build_timeout):
            m.status, m.detail = "no build", f"see {os.path.relpath(log, ROOT)}"
            return
        timeout = max(60.0, 3.0 * baseline_seconds + 30.0)
        status, detail = "pass", ""
        if m.tests:
            status, detail = run_tests(args, m.tests, timeout, f"{m.id}.first")
        if status == "pass":
            rest = "*" if not m.tests else f"*-{m.tests}"
            status, detail = run_tests(args, rest, timeout, m.id)
        if status == "pass":
            m.status = "equivalent" if m.equivalent else "survived"
            m.detail = m.equivalent or ""
        else:
            m.status = "killed"
            m.detail = {"fail": detail, "crash": f"crash: {detail}", "timeout": f"timeout: {detail}"}[status]
    finally:
        # Restore first, undisturbed by a second Ctrl-C.
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        with open(path, "w", encoding="utf-8") as f:
            f.write(original)
        os.remove(journal_path(args))
        signal.signal(signal.SIGINT, previous)
        m.seconds = time.monotonic() - start


def table(mutants):
    rows = [("mutant", "file", "result", "detail")]
    for m in mutants:
        rows.append((m.id, os.path.relpath(m.file, "src") if m.file.startswith("src/") else m.file, m.status, m.detail))
    widths = [max(len(r[i]) for r in rows) for i in range(3)]
    lines = []
    for i, r in enumerate(rows):
        lines.append("| " + " | ".join(r[c].ljust(widths[c]) for c in range(3)) + " | " + r[3] + " |")
        if i == 0:
            lines.append("|" + "|".join("-" * (w + 2) for w in widths) + "|---|")
    return "\n".join(lines)


def summary(mutants):
    ran = [m for m in mutants if m.status != "not run"]
    killed = sum(m.status == "killed" for m in ran)
    equivalent = sum(m.status == "equivalent" for m in ran)
    survived = sum(m.status == "survived" for m in ran)
    nobuild = sum(m.status == "no build" for m in ran)
    scored = killed + survived + equivalent
    ratio = 100.0 * killed / scored if scored else 0.0
    folders = sorted({m.file.split("/")[1] for m in ran if m.file.startswith("src/")})
    text = (f"{len(ran)} mutants in {len(folders)} library folders ({', '.join(folders)}): "
            f"{killed} killed, {survived} survived, {equivalent} equivalent, {nobuild} did not build. "
            f"Kill ratio {killed}/{scored} = {ratio:.1f} %")
    if equivalent:
        text += f" ({100.0 * killed / (scored - equivalent):.1f} % of the non-equivalent ones)" if scored > equivalent else ""
    return text + ".", survived, nobuild


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", default=os.path.join(ROOT, "tests", "mutants.txt"))
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", default="*")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--no-fail-fast", action="store_true",
                    help="run the whole filter of each mutant and list every failing test (slower)")
    ap.add_argument("--build-timeout", type=float, default=1800.0)
    args = ap.parse_args()
    args.build = os.path.abspath(args.build)
    args.jobs = max(1, args.jobs)
    args.work = os.path.join(args.build, "mutate")

    mutants, errors = parse_list(args.list)
    errors += check_sources(mutants, os.path.relpath(args.list, ROOT))
    if errors:
        print("mutate: refused:\n  " + "\n  ".join(errors), file=sys.stderr)
        return 2
    selected = [m for m in mutants if any(fnmatch.fnmatchcase(m.id, g) for g in args.only.split(","))]
    if args.check:
        print(f"mutate: {len(mutants)} mutants, every original text present exactly once")
        return 0
    if not selected:
        print(f"mutate: no mutant matches {args.only!r}", file=sys.stderr)
        return 2
    if not os.path.isfile(os.path.join(args.build, "CMakeCache.txt")):
        print(f"mutate: {args.build} is not a configured build folder (run `make build` first)", file=sys.stderr)
        return 2
    os.makedirs(args.work, exist_ok=True)
    restore_from_journal(args)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, on_signal)

    interrupted = None
    try:
        print(f"mutate: building and running the unmutated suite ({args.jobs} shards)...", flush=True)
        if not build(args, os.path.join(args.work, "baseline.build.log")):
            print("mutate: the unmutated sources do not build", file=sys.stderr)
            return 2
        filter_errors = check_filters(mutants, list_tests(args), os.path.relpath(args.list, ROOT))
        if filter_errors:
            print("mutate: refused:\n  " + "\n  ".join(filter_errors), file=sys.stderr)
            return 2
        t0 = time.monotonic()
        status, detail = run_tests(args, "*", 3600.0, "baseline")
        baseline = time.monotonic() - t0
        if status != "pass":
            print(f"mutate: the unmutated suite does not pass ({status}: {detail}); nothing to measure", file=sys.stderr)
            return 2
        print(f"mutate: baseline suite {baseline:.0f} s; per-mutant test timeout {max(60.0, 3 * baseline + 30):.0f} s", flush=True)
        for i, m in enumerate(selected, 1):
            apply_and_test(args, m, baseline)
            print(f"[{i:3d}/{len(selected)}] {m.status:10s} {m.id}  {m.detail}  ({m.seconds:.0f} s)", flush=True)
    except Interrupted as e:
        interrupted = str(e)
    finally:
        # The sources are the originals again: rebuild so the build folder matches them.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        build(args, os.path.join(args.work, "restore.build.log"))

    text, survived, nobuild = summary(selected)
    report = table(selected) + "\n\n" + text + "\n"
    if interrupted:
        report += f"\nInterrupted ({interrupted}); every source file is restored.\n"
    with open(os.path.join(args.work, "report.md"), "w") as f:
        f.write(report)
    print("\n" + report)
    if interrupted:
        return 130
    return 1 if survived or nobuild else 0


if __name__ == "__main__":
    sys.exit(main())
