#!/usr/bin/env python3
"""clang-tidy over the project's translation units, skipping those whose input is unchanged
since a clean run.

clang-tidy is a pure function of its input: the translation unit after preprocessing, the
checks in .clang-tidy and the clang-tidy build. A TU whose key (a SHA-256 over these three) is
listed in tests/lint/tidy-clean.txt was found clean with exactly that input, so checking it again
cannot find anything; every other TU is checked. Any change to a .cpp, to a header it includes
(project, generated or system), to the compile flags that reach the preprocessor, to .clang-tidy
or to clang-tidy itself changes the key, so a change is always checked before it lands.

The key's preprocessing is clang++'s own (-E -P, the TU's compile command from
compile_commands.json), so it sees the same #if branches as clang-tidy. Absolute paths of the
source and build trees are replaced by placeholders, so a clone in another folder gets the same
keys. Keys depend on the build configuration (macros such as FTWIRE_HAVE_TORCH reach the
preprocessor): record them from the release build, the one CI runs.

Usage: tidy.py SRC BUILD [--scope REGEX] [--update] [--full] [-j N]
  --update  rewrite tidy-clean.txt with the keys of every TU in scope found clean (run it after
            a change, before committing; it never records a TU with findings)
  --full    ignore tidy-clean.txt and check every TU in scope
Exit status: 0 clean, 1 findings, 2 usage or tool error.
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import shlex
import shutil
import subprocess
import sys

NOISE = re.compile(r"^(\d+ warnings? (and \d+ errors? )?generated|Suppressed \d+ warnings|"
                   r"Use -header-filter=|Use -system-headers)")


def fail(msg):
    print(f"tidy: {msg}", file=sys.stderr)
    sys.exit(2)


def project_tus(src, build, scope):
    """The .cpp files of common/, services/ and tests/ in scope that this build compiles."""
    out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard", "--",
                          "common/*", "services/*", "tests/*"],
                         cwd=src, capture_output=True, text=True, check=True).stdout.split()
    try:
        with open(os.path.join(build, "compile_commands.json"), encoding="utf-8") as f:
            entries = json.load(f)
    except (OSError, ValueError) as e:
        fail(f"cannot read {build}/compile_commands.json: {e}")
    by_file = {os.path.normpath(e["file"]): e for e in entries}
    tus = []
    for rel in sorted(out):
        if not rel.endswith(".cpp") or not re.search(scope, rel):
            continue
        entry = by_file.get(os.path.normpath(os.path.join(src, rel)))
        if entry is not None and os.path.isfile(os.path.join(src, rel)):
            tus.append((rel, entry))
    return tus


def preprocess_args(entry, clangxx):
    """The TU's compile command turned into `clang++ ... -E -P` writing to stdout (no depfile)."""
    args = entry.get("arguments") or shlex.split(entry["command"])
    out = [clangxx]
    skip = False
    for a in args[1:]:
        if skip:
            skip = False
            continue
        if a in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
            continue
        if a in ("-c", "-MD", "-MMD") or a.startswith("-o"):
            continue
        out.append(a)
    return out + ["-E", "-P", "-w"]


def key_of(rel, entry, src, build, clangxx, salt):
    p = subprocess.run(preprocess_args(entry, clangxx), cwd=entry["directory"],
                       capture_output=True)
    if p.returncode != 0:
        return rel, None, p.stderr.decode(errors="replace").strip().splitlines()[:3]
    text = p.stdout.replace(os.path.abspath(build).encode(), b"@BUILD@")
    text = text.replace(os.path.abspath(src).encode(), b"@SRC@")
    h = hashlib.sha256(salt)
    h.update(rel.encode() + b"\0")
    h.update(text)
    return rel, h.hexdigest(), None


def run_tidy(rel, build, src):
    p = subprocess.run(["clang-tidy", "-p", build, "--quiet", rel], cwd=src,
                       capture_output=True, text=True)
    lines = [l for l in (p.stdout + p.stderr).splitlines() if l.strip() and not NOISE.match(l)]
    return rel, p.returncode, lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src")
    ap.add_argument("build")
    ap.add_argument("--scope", default=".")
    ap.add_argument("--update", action="store_true")
    ap.add_argument("--full", action="store_true")
    ap.add_argument("-j", "--jobs", type=int, default=2)
    a = ap.parse_args()
    src, build = os.path.abspath(a.src), os.path.abspath(a.build)
    manifest = os.path.join(src, "tests", "lint", "tidy-clean.txt")

    clangxx = shutil.which("clang++")
    if shutil.which("clang-tidy") is None or clangxx is None:
        fail("needs clang-tidy and clang++ (deploy/install-deps.sh lint)")
    version = subprocess.run(["clang-tidy", "--version"], capture_output=True).stdout
    with open(os.path.join(src, ".clang-tidy"), "rb") as f:
        salt = hashlib.sha256(version + b"\0" + f.read()).digest()

    recorded = {}
    if os.path.isfile(manifest) and not a.full:
        with open(manifest, encoding="utf-8") as f:
            for line in f:
                parts = line.split()
                if len(parts) == 2 and not line.startswith("#"):
                    recorded[parts[1]] = parts[0]

    tus = project_tus(src, build, a.scope)
    if not tus:
        fail(f"no translation unit in scope '{a.scope}' in {build}/compile_commands.json")
    keys = {rel: None for rel, _ in tus}
    if a.update or not a.full:  # a full check that records nothing needs no key
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            for rel, key, err in pool.map(lambda t: key_of(t[0], t[1], src, build, clangxx, salt), tus):
                if key is None:
                    print(f"tidy: {rel}: preprocessing failed, checking it: {' | '.join(err)}",
                          file=sys.stderr)
                keys[rel] = key
    todo = [rel for rel, _ in tus if keys[rel] is None or recorded.get(rel) != keys[rel]]

    failed = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for rel, rc, lines in pool.map(lambda r: run_tidy(r, build, src), todo):
            for l in lines:
                print(l)
            if rc != 0:
                failed.append(rel)
            sys.stdout.flush()

    if a.update:
        clean = {rel: keys[rel] for rel, _ in tus if rel not in failed and keys[rel] is not None}
        # Entries outside this run's scope stay while their file exists.
        kept = {r: k for r, k in recorded.items()
                if r not in keys and os.path.isfile(os.path.join(src, r))}
        clean.update(kept)
        with open(manifest, "w", encoding="utf-8") as f:
            f.write("# Translation units found clean by clang-tidy, keyed by their preprocessed\n"
                    "# input, .clang-tidy and the clang-tidy build (tests/lint/tidy.py).\n"
                    "# Written only by `tests/lint/check.sh tidy-update`; never edit by hand.\n")
            for rel in sorted(clean):
                f.write(f"{clean[rel]} {rel}\n")
    print(f"clang-tidy: {len(tus)} translation units in scope: {len(todo) - len(failed)} checked "
          f"clean now, {len(tus) - len(todo)} unchanged since a clean run, {len(failed)} with "
          f"findings{' (' + ', '.join(failed) + ')' if failed else ''}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
