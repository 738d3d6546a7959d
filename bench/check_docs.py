#!/usr/bin/env python3
"""Checks that the figures quoted in README.md and docs/*.md are those of the bench output files
they come from (issue 18). Cheap: it reads text files only.

A figure block is a paragraph or a table (lines up to the next blank line) that follows a marker

    <!-- figures: docs/results/planner/courtyard.txt [more files ...] -->

Every number of the block, outside `code`, must be one of its sources' numbers as the doc rounds
it: "2.02" matches 2.0191, "62,319" matches 62319.2, "60.6k" matches 60631.0, "4.49 M" matches
4492912, "45x" matches 44.8.
A block that copies its source (two or more of its lines are lines of a source) must be a whole
block of that source, line for line: a table embedded from a file that has since gained rows, or
a summary whose counts changed, fails even where each of its numbers occurs somewhere in the file.
A block with measured-looking figures (seconds, speed-ups, percentages, thousands) and no marker
or any number with decimals is an error too (`<!-- figures: none -->` marks one whose numbers are
settings or the paper's own, not our results),
unless its first line is listed in bench/check_docs_pending.txt (figures whose
source is still to be written; that list only ever shrinks). Exit status 1 on any error.

  bench/check_docs.py [REPO_ROOT]
  bench/check_docs.py --self-test   # a changed figure, an unmarked figure block: both must fail
"""
import os
import re
import shutil
import sys
import tempfile

DOCS = ["README.md"] + [f"docs/{n}.md" for n in ["PLANNER", "RESULTS", "DDS", "ARCHITECTURE", "FORMATS", "FIELD", "PLAN_SCHEMA"]]
MARKER = re.compile(r"<!--\s*figures:\s*(.*?)\s*-->")
HEADING = re.compile(r"#{1,6} ")  # a Markdown heading (a wrapped line starting "#18" is not one)
# A number: optional thousands separators, optional decimals, optional k suffix (thousands), an
# " M" (millions), an optional x (a speed-up); not a word's part ("2-opt").
NUMBER = re.compile(r"(?<![\w.])(\d{1,3}(?:,\d{3})+|\d+)(\.\d+)?(k| M(?=\s))?x?(?![\w])(?!-[A-Za-z])")
# Numbers that name things, not figures: "issue 18", "Eq. 4", "Alg. 1", "Sec. 7", "Fig. 5".
NAMING = re.compile(r"(?i:issue|Eq\.|Eqs\.|Alg\.|Sec\.|Fig\.|Table|Tables|part|session|ROS|C\+\+)\s$")
SOURCE_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
# What a measurement looks like in prose: a unit of time or a ratio, a percentage, thousands.
MEASURED = re.compile(r"\d(?:\.\d+)?\s?(?:(?:s|ms|x|MB|GiB|kB|Mrays/s)\b|%)|\d,\d{3}|\d\.\d+k\b")
# Any number with decimals ("F 96.43", "P 67.5 -> 78.0") is a figure too: a block of them needs a
# marker, a source or `none` (settings, the paper's own figures).
DECIMAL = re.compile(r"(?<![\w.])\d+\.\d+(?![\w.])")
CODE = re.compile(r"`[^`]*`")
LINK = re.compile(r"\]\([^)]*\)")


SEPARATOR = re.compile(r"^[\s|:-]*$")


_BLOCKS = {}


def source_blocks(root, files):
    """The blank-line separated blocks of the source files, each a list of stripped lines, and
    the set of their lines."""
    key = (root, tuple(files))
    if key in _BLOCKS:
        return _BLOCKS[key]
    out = []
    for f in files:
        with open(os.path.join(root, f), encoding="utf-8", errors="replace") as fh:
            for b in re.split(r"\n[ \t]*\n", fh.read().replace("\r\n", "\n")):
                lines = [l.strip() for l in b.split("\n") if l.strip()]
                if lines:
                    out.append(lines)
    _BLOCKS[key] = (out, {l for b in out for l in b})
    return _BLOCKS[key]


def stale_copy(block, sources):
    """True if the block copies lines of its sources but is not one of their blocks verbatim."""
    sources_blocks, copied = sources
    content = [l.strip() for l in block]
    hits = sum(1 for l in content if len(l) >= 20 and not SEPARATOR.match(l) and l in copied)
    return hits >= 2 and content not in sources_blocks


def source_numbers(root, files):
    values = []
    for f in files:
        path = os.path.join(root, f)
        if not os.path.isfile(path):
            raise FileNotFoundError(f)
        with open(path, encoding="utf-8", errors="replace") as fh:
            for m in SOURCE_NUMBER.finditer(fh.read()):
                values.append(float(m.group(0)))
    return values


def doc_figures(line):
    """(text, value, decimals, scale) of every number in a doc line outside code and links."""
    text = LINK.sub("]", CODE.sub("", line))
    out = []
    for m in NUMBER.finditer(text):
        if NAMING.search(text[: m.start()]):
            continue
        whole, frac, k = m.group(1), m.group(2) or "", m.group(3)
        value = float(whole.replace(",", "") + frac)
        scale = {None: 1.0, "k": 1000.0, " M": 1e6}[k]
        out.append((m.group(0), value, len(frac) - 1 if frac else 0, scale))
    return out


def matches(value, decimals, scale, sources):
    # The doc's figure is a source number rounded to the doc's decimals (half a unit either way).
    tol = 0.5 * 10 ** (-decimals) + 1e-9
    # Magnitudes: a doc figure is read without its sign ("2.12 ms less" is the source's -2.12).
    return any(abs(abs(s) / scale - value) <= tol for s in sources)


def blocks(lines):
    """(first line index, marker sources or None, lines) for each paragraph / table."""
    i, n = 0, len(lines)
    in_code = False
    while i < n:
        line = lines[i]
        if line.startswith("```"):
            in_code = not in_code
            i += 1
            continue
        if in_code or not line.strip() or HEADING.match(line):  # a heading ends a block
            i += 1
            continue
        sources = None
        m = MARKER.search(line)
        if m:
            sources = m.group(1).split()
            i += 1
            if i >= n:
                break
        start = i
        while (i < n and lines[i].strip() and not lines[i].startswith("```") and not HEADING.match(lines[i])
               and not MARKER.search(lines[i])):
            i += 1
        yield start, sources, lines[start:i]


def check(root):
    errors = []
    pending_path = os.path.join(root, "bench/check_docs_pending.txt")
    pending = set()
    if os.path.isfile(pending_path):
        with open(pending_path, encoding="utf-8") as fh:
            pending = {l.rstrip("\n") for l in fh if l.strip() and not l.startswith("#")}
    used_pending = set()
    checked = 0
    for doc in DOCS:
        with open(os.path.join(root, doc), encoding="utf-8") as fh:
            lines = fh.read().split("\n")
        for start, sources, block in blocks(lines):
            if sources == ["none"]:  # settings or protocol, not measurements
                continue
            if sources is None:
                bare = [LINK.sub("]", CODE.sub("", l)) for l in block]
                if any(MEASURED.search(l) or DECIMAL.search(l) for l in bare):
                    if block[0] in pending:
                        used_pending.add(block[0])
                    else:
                        errors.append(f"{doc}:{start + 1}: figures without a source marker: {block[0][:90]}")
                continue
            try:
                values = source_numbers(root, sources)
            except FileNotFoundError as e:
                errors.append(f"{doc}:{start}: source {e} does not exist")
                continue
            if stale_copy(block, source_blocks(root, sources)):
                errors.append(f"{doc}:{start + 1}: copies {' '.join(sources)} but is not one of its blocks "
                              f"verbatim (re-embed it): {block[0][:70]}")
            for k, line in enumerate(block):
                for text, value, decimals, scale in doc_figures(line):
                    checked += 1
                    if not matches(value, decimals, scale, values):
                        errors.append(f"{doc}:{start + k + 1}: {text} is not in {' '.join(sources)}")
    for name in sorted(os.listdir(os.path.join(root, "docs"))):
        if name.endswith(".md") and f"docs/{name}" not in DOCS:
            errors.append(f"docs/{name}: not checked (add it to DOCS in bench/check_docs.py)")
    for stale in sorted(pending - used_pending):
        errors.append(f"bench/check_docs_pending.txt: no longer in the docs (remove it): {stale[:90]}")
    return checked, len(used_pending), errors


def self_test(root):
    """The check fails where it must: on a copy with one sourced figure changed, and with one
    figure block added without a marker."""
    with tempfile.TemporaryDirectory() as tmp:
        for d in ["docs", "bench"]:
            shutil.copytree(os.path.join(root, d), os.path.join(tmp, d))
        shutil.copy(os.path.join(root, "README.md"), tmp)
        _, _, errors = check(tmp)
        if errors:
            print("self-test: the unchanged copy fails:", errors[0])
            return 1
        readme = os.path.join(tmp, "README.md")
        text = open(readme, encoding="utf-8").read()
        m = re.search(r"<!-- figures:[^\n]*-->\n[^`]{0,400}?(\d+\.\d{2,})", text)
        changed = text[: m.start(1)] + str(float(m.group(1)) + 1.0) + text[m.end(1):]
        open(readme, "w", encoding="utf-8").write(changed)
        _, _, errors = check(tmp)
        if not any(str(float(m.group(1)) + 1.0) in e for e in errors):
            print("self-test: a changed figure passed")
            return 1
        for added in ["A new run took 12.5 s.", "Ours now scores F 96.43 (P 97.1 / R 95.8)."]:
            open(readme, "w", encoding="utf-8").write(text + "\n" + added + "\n")
            _, _, errors = check(tmp)
            if not any("without a source marker" in e for e in errors):
                print("self-test: an unmarked figure passed:", added)
                return 1
        # A copied table that lost a row (its source gained one since) must fail too.
        results = os.path.join(tmp, "docs/RESULTS.md")
        rtext = open(results, encoding="utf-8").read()
        rows = re.search(r"<!-- figures: [^\n]*-->\n\|[^\n]*\n\|---[^\n]*\n(\|[^\n]*\n)\|", rtext)
        open(readme, "w", encoding="utf-8").write(text)
        open(results, "w", encoding="utf-8").write(rtext[: rows.start(1)] + rtext[rows.end(1):])
        _, _, errors = check(tmp)
        if not any("verbatim" in e for e in errors):
            print("self-test: a copied table with a row left out passed")
            return 1
    print("check_docs self-test: a changed figure, an unmarked one and a stale copy all fail")
    return 0


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--self-test":
        return self_test(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    checked, pending, errors = check(root)
    for e in errors:
        print(e)
    print(f"check_docs: {checked} figures checked against their sources, {pending} blocks pending a source, "
          f"{len(errors)} errors")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
