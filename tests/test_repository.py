"""The repository carries its own reference data: no tracked text file points at the former shared reference
folder or at an absolute path of a machine (the data lie in lmpsed/data, read through lmpsed.data)."""
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# built from pieces so that this file does not contain the forbidden strings itself
_SHARED_REF = "shared" + "/" + "reference"
_ABS_DIRS = ["work", "home", "root", "Users"]
# an absolute path starts a token: not preceded by a word character or by a path character ("docs/work/" is relative)
_START = r"(?<![\w./~-])"
FORBIDDEN = [
    (re.escape(_SHARED_REF), _SHARED_REF),
    *[(_START + re.escape("/" + d + "/"), "/" + d + "/") for d in _ABS_DIRS],
    (_START + re.escape("/" + "tmp" + "/") + r"[\w.-]", "/" + "tmp" + "/<path>"),
    (re.escape("C" + ":" + "\\"), "C" + ":" + "\\"),
]
PATTERN = re.compile("|".join(f"(?:{p})" for p, _ in FORBIDDEN))


def tracked_files():
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    return [ROOT / name for name in out.decode().split("\0") if name]


def text_of(path):
    """The file's text, or None for a binary file (or one removed from the working tree but not yet from git)."""
    try:
        data = path.read_bytes()
    except (FileNotFoundError, IsADirectoryError):
        return None
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def test_git_lists_files():
    files = tracked_files()
    assert ROOT / "pyproject.toml" in files


def test_pattern_catches_the_forbidden_strings():
    for bad in ["../" + _SHARED_REF + "/x.csv", 'open("/' + 'work/main/x")', " /" + "home/u/x", "/" + "root/.x",
                "/" + "Users/x/y", "cd /" + "tmp/run1", "C" + ":" + "\\Users"]:
        assert PATTERN.search(bad), bad
    for fine in ["docs/work/x.md", "lmpsed/data/thesis_settling.csv", "runs/settling/AA", "https://x.org/home/",
                 "/" + "tmp/", "a/" + "tmp/b"]:
        assert not PATTERN.search(fine), fine


def test_no_shared_reference_or_absolute_machine_paths():
    offending = []
    for path in tracked_files():
        text = text_of(path)
        if text is None:
            continue
        for lineno, line in enumerate(text.splitlines(), 1):
            m = PATTERN.search(line)
            if m:
                offending.append(f"{path.relative_to(ROOT)}:{lineno}: {m.group(0)!r} in {line.strip()[:160]!r}")
    assert not offending, ("tracked files name the shared reference folder or an absolute path of a machine "
                           "(use lmpsed/data and relative paths):\n" + "\n".join(offending))
