"""Write (or compare) the data file of every case file: the check that a change of the builder keeps the same
particles.

    python benchmarks/builder_datafiles.py write DIR      # DIR/<case path>.data and DIR/index.json (sha256)
    python benchmarks/builder_datafiles.py compare DIR    # build again, compare with DIR's hashes; exit 1 on any change

Run ``write`` with the old code (e.g. from a ``git worktree`` of the last commit, ``PYTHONPATH=...``) and
``compare`` with the new one. Cases that do not build (a bed file missing, ...) are listed as errors in both.
"""
import hashlib
import json
import sys
import time
from pathlib import Path

from lmpsed.builder import build_system
from lmpsed.deck import data_file
from lmpsed.scenario import load_case

ROOT = Path(__file__).resolve().parents[1]


def digests() -> dict:
    out = {}
    for path in sorted((ROOT / "cases").rglob("*.toml")):
        name = str(path.relative_to(ROOT))
        t0 = time.perf_counter()
        try:
            text = data_file(build_system(load_case(path)))
        except Exception as exc:            # noqa: BLE001  (reported, compared as such)
            out[name] = {"error": f"{type(exc).__name__}: {exc}"}
            continue
        out[name] = {"sha256": hashlib.sha256(text.encode()).hexdigest(), "atoms": text.count("\n"),
                     "build_s": round(time.perf_counter() - t0, 3)}
    return out


def main(argv) -> int:
    mode, folder = argv[1], Path(argv[2])
    new = digests()
    if mode == "write":
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "index.json").write_text(json.dumps(new, indent=1) + "\n")
        print(f"{len(new)} cases, {sum('error' in v for v in new.values())} errors -> {folder / 'index.json'}")
        return 0
    old = json.loads((folder / "index.json").read_text())
    bad = 0
    for name in sorted(set(old) | set(new)):
        a, b = old.get(name, {}), new.get(name, {})
        same = a.get("sha256") == b.get("sha256") and a.get("error") == b.get("error")
        bad += not same
        print(f"{'same' if same else 'DIFFERENT':9s} {name}  build {a.get('build_s')} s -> {b.get('build_s')} s"
              + ("" if same else f"  old {a} new {b}"))
    print(f"{len(new)} cases, {bad} different")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
