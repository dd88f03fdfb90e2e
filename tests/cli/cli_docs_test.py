#!/usr/bin/env python3
"""Every command's --help options against docs/cli.md (issue 20): each option a command takes is
documented in its section of docs/cli.md or in a section that applies to it (the shared measure
and loading options, the frame options); each option its own section names, and each shared
option, exists, unless docs/cli.md lists it as not built yet.

usage: cli_docs_test.py   (POSEGEO_CLI in the environment)
"""
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
POSEGEO = os.environ["POSEGEO_CLI"]
DOC = open(os.path.join(ROOT, "docs", "cli.md"), encoding="utf-8").read()
FLAG = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")

# Sections of docs/cli.md by their '## ' title.
sections = {}
for part in re.split(r"^## ", DOC, flags=re.M)[1:]:
    title, _, body = part.partition("\n")
    sections[title.strip()] = body


def flags(text):
    return set(FLAG.findall(text))


def section(prefix):
    hits = [body for title, body in sections.items() if title.startswith(prefix)]
    assert hits, f"docs/cli.md has no section '{prefix}'"
    return hits[0]


status = section("Departures and status")
planned = flags(status.split("Not built yet", 1)[1]) if "Not built yet" in status else set()
general = {"--help", "--json", "--threads"}  # the opening paragraph: every subcommand
shared_measure = flags(section("Shared measure options").split("Loading options", 1)[0])
loading = flags(section("Shared measure options").split("Loading options", 1)[1]) | flags(section("Loading options"))
frames = flags(section("Frames"))

COMMANDS = {  # command -> (its section, the shared sets that apply to it)
    "info": ("info", [loading]),
    "fk": ("fk", [loading, frames]),
    "distance": ("distance", [loading, shared_measure]),
    "geodesic": ("geodesic", [loading, shared_measure]),
    "matrix": ("matrix", [loading, shared_measure, frames]),
    "reproduce": ("reproduce", []),
    "knn": ("knn", [loading, shared_measure, frames]),
    "view motion": ("view", [loading, frames]),
    "view between": ("view", [loading, shared_measure]),
    "view embedding": ("view", [loading, shared_measure, frames]),
    "view neighbours": ("view", [loading]),
}
MEASURING = {"distance", "geodesic", "matrix", "knn", "view between", "view embedding"}

failures = []
for cmd, (title, shared) in COMMANDS.items():
    p = subprocess.run([POSEGEO, *cmd.split(), "--help"], capture_output=True, text=True)
    if p.returncode != 0:
        failures.append(f"{cmd} --help: exit {p.returncode}")
        continue
    # Option lines of CLI11's help: "  -h,--help", "  --metric TEXT ..."
    have = set()
    for line in p.stdout.splitlines():
        m = re.match(r"\s+(?:-\w,\s*)?(--[a-z][a-z0-9-]*)", line)
        if m:
            have.add(m.group(1))
    own = flags(section(title))
    allowed = own | general | set().union(*shared) if shared else own | general
    for f in sorted(have - allowed):
        failures.append(f"{cmd}: {f} is not documented in docs/cli.md ('{title}' or a shared section)")
    if title != "view":  # the view section names the options of all its scenes: checked below
        for f in sorted((own - planned) - have):
            failures.append(f"{cmd}: docs/cli.md's '{title}' names {f}, which {cmd} does not take")
    if cmd in MEASURING:
        # --metric where the command chooses one; --threads where it computes in parallel
        exempt = {"--json", "--threads"} | ({"--metric"} if cmd in ("geodesic", "view between") else set())
        for f in sorted((shared_measure - planned - exempt) - have):
            failures.append(f"{cmd}: measures, but lacks the shared measure option {f}")

# The view section's options each exist in some view scene.
view_have = set()
for cmd in [c for c in COMMANDS if c.startswith("view ")]:
    view_have |= {m.group(1) for line in subprocess.run([POSEGEO, *cmd.split(), "--help"], capture_output=True,
                                                         text=True).stdout.splitlines()
                  if (m := re.match(r"\s+(?:-\w,\s*)?(--[a-z][a-z0-9-]*)", line))}
for f in sorted((flags(section("view")) - planned) - view_have):
    failures.append(f"view: docs/cli.md names {f}, which no view scene takes")

for f in failures:
    print("FAIL:", f)
print(f"{len(COMMANDS) + 1 - len({f.split(':')[0] for f in failures})} passed, "
      f"{len({f.split(':')[0] for f in failures})} failed")
sys.exit(1 if failures else 0)
