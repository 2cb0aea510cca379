#!/usr/bin/env python3
"""Every C++ source of the project is formatted by the repository's .clang-format.

Run with the repository root as the only argument (CTest does). A file that clang-format would
change fails the test with its name; `clang-format -i FILE` fixes it.
"""

import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

FOLDERS = ("core", "scenarios", "sim", "vision", "app", "tests", "bench", "fuzz")
SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}


def find_root() -> pathlib.Path:
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        return pathlib.Path(sys.argv.pop(1)).resolve()
    return pathlib.Path(__file__).resolve().parents[2]


ROOT = find_root()


def sources():
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in SUFFIXES and "build" not in path.relative_to(ROOT).parts:
                yield path


def unformatted(clang_format: str, paths):
    """The paths clang-format would change (its --dry-run warns once per file it would)."""
    bad = []
    paths = list(paths)
    for i in range(0, len(paths), 50):
        batch = paths[i:i + 50]
        out = subprocess.run([clang_format, "--dry-run", "--style=file", *map(str, batch)],
                             cwd=ROOT, capture_output=True, text=True, check=False)
        for p in batch:
            if f"{p}:" in out.stderr:
                bad.append(p)
    return bad


class FormatTest(unittest.TestCase):
    def setUp(self):
        self.clang_format = shutil.which("clang-format")
        self.assertIsNotNone(self.clang_format,
                             "clang-format is missing (scripts/debian-packages.txt names it)")

    def test_every_source_is_formatted(self):
        files = list(sources())
        self.assertGreater(len(files), 100)
        bad = unformatted(self.clang_format, files)
        names = [str(p.relative_to(ROOT)) for p in bad]
        self.assertEqual(names, [], "not formatted (clang-format -i): " + " ".join(names))

    def test_the_check_sees_an_unformatted_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            shutil.copy(ROOT / ".clang-format", tmp)
            ugly = pathlib.Path(tmp) / "ugly.cpp"
            ugly.write_text("int  f( int x ){return x;}\n", encoding="utf-8")
            tidy = pathlib.Path(tmp) / "tidy.cpp"
            tidy.write_text("int f(int x) { return x; }\n", encoding="utf-8")
            self.assertEqual(unformatted(self.clang_format, [ugly, tidy]), [ugly])


if __name__ == "__main__":
    unittest.main()
