#!/usr/bin/env python3
"""Checks docs/FIELD.md's COLMAP commands against the colmap on this machine: every subcommand
exists and every option it is given is one that `colmap SUBCOMMAND -h` lists. Run by CTest when
colmap is installed (Debian's 3.8: `apt-get install colmap`).
    colmap_commands.py FIELD.md [COLMAP]"""
import os
import re
import subprocess
import sys

field, colmap = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else "colmap")
text = open(field, encoding="utf-8").read()
# Shell blocks, with continued lines joined.
blocks = re.findall(r"```(?:sh|bash)\n(.*?)```", text, re.S)
commands = []
for block in blocks:
    for line in block.replace("\\\n", " ").splitlines():
        for part in line.split("&&"):
            words = part.split()
            if len(words) >= 2 and words[0] == "colmap":
                commands.append((words[1], [w for w in words[2:] if w.startswith("--")]))
if not commands:
    sys.exit("no colmap command found in " + field)
env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
errors = []
for sub, options in commands:
    help_text = subprocess.run([colmap, sub, "-h"], capture_output=True, text=True, env=env)
    out = help_text.stdout + help_text.stderr
    listed = set(re.findall(r"^\s+(--[A-Za-z0-9_.]+)", out, re.M))
    if not listed and "requires CUDA" in out:
        # Debian's build has no CUDA, and COLMAP's dense stereo has no CPU path: FIELD.md says so.
        print(f"colmap {sub}: needs a CUDA build of COLMAP (this one has none); its options not checked")
        continue
    if not listed:
        errors.append(f"colmap {sub}: no such subcommand (its -h lists no option)")
        continue
    for o in options:
        if o not in listed:
            errors.append(f"colmap {sub} {o}: not an option of this colmap")
for e in errors:
    print(e)
print(f"{len(commands)} colmap commands, {sum(len(o) for _, o in commands)} options checked, {len(errors)} errors")
sys.exit(1 if errors else 0)
