#!/usr/bin/env python3
"""clang-tidy, with the repository's .clang-tidy, finds nothing in core/ and sim/.

Run with the repository root and the build folder (its compile_commands.json) as arguments
(CTest does). The check set and why each is in it: .clang-tidy. Only core/ and sim/, the math
and the physics: clang-tidy parses Eigen and Bullet for each file (about 8 s of CPU a file), so
the whole tree would add minutes to the test command.
"""

import concurrent.futures
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

FOLDERS = ("core", "sim")


def find_dirs():
    args = []
    while len(args) < 2 and len(sys.argv) > 1 and pathlib.Path(sys.argv[1]).is_dir():
        args.append(sys.argv.pop(1))
    root = pathlib.Path(args[0]).resolve() if args else pathlib.Path(__file__).resolve().parents[2]
    build = pathlib.Path(args[1]).resolve() if len(args) > 1 else root / "build" / "release"
    return root, build


ROOT, BUILD = find_dirs()


def sources():
    for folder in FOLDERS:
        yield from sorted((ROOT / folder).glob("*.cpp"))


def findings(clang_tidy: str, build: pathlib.Path, path: pathlib.Path) -> list:
    """clang-tidy's warnings and errors for one file, as 'file:line:col: warning: ... [check]'."""
    out = subprocess.run([clang_tidy, "-p", str(build), "--quiet", str(path)], cwd=ROOT,
                         capture_output=True, text=True, check=False)
    return [line for line in out.stdout.splitlines() if ": warning: " in line or ": error: " in line]


class TidyTest(unittest.TestCase):
    def setUp(self):
        self.clang_tidy = shutil.which("clang-tidy")
        self.assertIsNotNone(self.clang_tidy,
                             "clang-tidy is missing (scripts/debian-packages.txt names it)")
        self.assertTrue((BUILD / "compile_commands.json").is_file(),
                        f"no compile_commands.json in {BUILD}")

    def test_core_and_sim_are_clean(self):
        files = list(sources())
        self.assertGreater(len(files), 30)
        with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
            found = [f for fs in pool.map(lambda p: findings(self.clang_tidy, BUILD, p), files)
                     for f in fs]
        self.assertEqual(found, [], "clang-tidy (.clang-tidy):\n" + "\n".join(found))

    def test_the_check_sees_a_finding(self):
        # A by-value copy in a range loop (performance-for-range-copy), in a file of its own.
        with tempfile.TemporaryDirectory() as tmp:
            shutil.copy(ROOT / ".clang-tidy", tmp)
            bad = pathlib.Path(tmp) / "bad.cpp"
            bad.write_text("#include <string>\n#include <vector>\n"
                           "int f(const std::vector<std::string>& v) {\n"
                           "  int n = 0;\n  for (const auto s : v) n += s.size();\n  return n;\n}\n",
                           encoding="utf-8")
            (pathlib.Path(tmp) / "compile_commands.json").write_text(
                f'[{{"directory": "{tmp}", "file": "{bad}", '
                f'"command": "c++ -std=c++20 -c {bad}"}}]', encoding="utf-8")
            found = findings(self.clang_tidy, pathlib.Path(tmp), bad)
            self.assertTrue(any("performance-for-range-copy" in f for f in found), found)


if __name__ == "__main__":
    unittest.main()
