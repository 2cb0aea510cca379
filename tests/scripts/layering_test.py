#!/usr/bin/env python3
"""The include layering of docs/architecture.md ("Layers"), checked on every source file.

    core/       Eigen and the C++ standard library only (and core/ itself)
    scenarios/  core/, nlohmann/json, the standard library and POSIX file calls
    sim/        core/, Bullet, Eigen, the standard library; never vision/, scenarios/ or app/
    vision/     core/, OpenCV, OSMesa/GL, Eigen, the standard library; never sim/ or app/
    app/        anything of the project; the only place CLI11 is included
    tests/, bench/, fuzz/  may include what they test, but never CLI11 (app/'s alone)

Run with the repository root as the only argument (CTest does), or from anywhere inside it.
"""

import pathlib
import re
import sys
import unittest

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.MULTILINE)
SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}
# POSIX headers the file-writing code uses (atomic writes, locks, signals).
POSIX = {"unistd.h", "fcntl.h", "signal.h", "pthread.h", "stdio.h", "sys/stat.h",
         "sys/types.h", "sys/file.h", "sys/wait.h", "sys/resource.h", "errno.h"}


def is_std(header: str) -> bool:
    """<vector>, <cmath>, ...: a bracketed name without a folder or an extension."""
    return "/" not in header and "." not in header


def category(delim: str, header: str) -> str:
    if delim == '"':
        return header.split("/", 1)[0] if "/" in header else "local"
    if is_std(header):
        return "std"
    if header.startswith("Eigen/"):
        return "eigen"
    if header.startswith(("btBulletDynamicsCommon", "BulletCollision/", "BulletDynamics/",
                          "LinearMath/", "bullet/")):
        return "bullet"
    if header.startswith("opencv2/"):
        return "opencv"
    if header.startswith(("GL/", "EGL/")):
        return "gl"
    if header.startswith("CLI/"):
        return "cli11"
    if header.startswith("nlohmann/"):
        return "json"
    if header.startswith("gtest/") or header.startswith("gmock/"):
        return "gtest"
    if header.startswith("benchmark/"):
        return "benchmark"
    if header in POSIX or header.startswith("sys/"):
        return "posix"
    return "other:" + header


ALLOWED = {
    "core": {"core", "std", "eigen"},
    "scenarios": {"scenarios", "core", "std", "eigen", "json", "posix"},
    "sim": {"sim", "core", "std", "eigen", "bullet"},
    "vision": {"vision", "core", "std", "eigen", "opencv", "gl"},
}
NEVER_OUTSIDE_APP = {"cli11"}


def includes(path: pathlib.Path):
    text = path.read_text(encoding="utf-8", errors="replace")
    for m in INCLUDE.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group(1), m.group(2)


def violations(root: pathlib.Path):
    """(file:line, include, why) for every include that breaks the layering."""
    found = []
    for folder in ("core", "scenarios", "sim", "vision", "app", "tests", "bench", "fuzz"):
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in SOURCE_SUFFIXES or "build" in path.parts:
                continue
            for line, delim, header in includes(path):
                cat = category(delim, header)
                where = f"{path.relative_to(root)}:{line}"
                if folder in ALLOWED and cat not in ALLOWED[folder] and cat != "local":
                    found.append((where, header, f"{folder}/ may include only "
                                  f"{', '.join(sorted(ALLOWED[folder]))}"))
                elif folder != "app" and cat in NEVER_OUTSIDE_APP:
                    found.append((where, header, "only app/ includes CLI11"))
    return found


def find_root() -> pathlib.Path:
    if len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
        return pathlib.Path(sys.argv.pop(1)).resolve()
    return pathlib.Path(__file__).resolve().parents[2]


ROOT = find_root()


class LayeringTest(unittest.TestCase):
    def test_the_tree_follows_the_layering(self):
        bad = violations(ROOT)
        self.assertEqual(bad, [], "\n".join(f"{w}: #include {h} ({why})" for w, h, why in bad))

    def test_the_check_sees_a_breach(self):
        # The check itself: a core header that includes Bullet, or sim/ that includes vision/.
        self.assertEqual(category("<", "BulletDynamics/btMultiBody.h"), "bullet")
        self.assertNotIn(category("<", "BulletDynamics/btMultiBody.h"), ALLOWED["core"])
        self.assertNotIn(category('"', "vision/renderer.hpp"), ALLOWED["sim"])
        self.assertNotIn(category("<", "opencv2/core.hpp"), ALLOWED["sim"])
        self.assertNotIn(category('"', "sim/world.hpp"), ALLOWED["vision"])
        self.assertEqual(category("<", "CLI/CLI.hpp"), "cli11")
        self.assertTrue(is_std("vector") and not is_std("unistd.h"))

    def test_the_folders_exist(self):
        for folder in ALLOWED:
            self.assertTrue((ROOT / folder).is_dir(), folder)


if __name__ == "__main__":
    unittest.main()
