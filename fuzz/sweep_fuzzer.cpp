// libFuzzer target: the sweep-file reader of scripts/sweep.py (load_sweep, then the first
// episodes it plans), through an embedded Python interpreter. The input is written as a sweep
// file beside a scenarios/ folder holding the shipped ones; load_sweep either returns or
// raises SweepError. Any other exception is a finding: its traceback is printed and the
// target aborts.
#include <Python.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

fs::path g_sweep_file;
PyObject* g_check = nullptr;

const char* kCheck = R"(
import itertools, sweep
def check(path):
    try:
        s = sweep.load_sweep(path)
    except sweep.SweepError:
        return
    for _ in itertools.islice(sweep.episodes(s), 1000):
        pass
)";

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const fs::path dir =
      fs::temp_directory_path() / ("valvesim_sweep_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sweeps");
  fs::create_symlink(fs::path(VALVESIM_SOURCE_DIR) / "scenarios", dir / "scenarios");
  g_sweep_file = dir / "sweeps" / "fuzz.json";
  Py_Initialize();
  PyObject* sys_path = PySys_GetObject("path");
  PyList_Insert(sys_path, 0, PyUnicode_FromString(VALVESIM_SOURCE_DIR "/scripts"));
  PyObject* globals = PyDict_New();
  PyDict_SetItemString(globals, "__builtins__", PyEval_GetBuiltins());
  PyObject* done = PyRun_String(kCheck, Py_file_input, globals, globals);
  if (!done) {
    PyErr_Print();
    std::abort();
  }
  Py_DECREF(done);
  g_check = PyDict_GetItemString(globals, "check");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(g_sweep_file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  PyObject* result = PyObject_CallFunction(g_check, "s", g_sweep_file.c_str());
  if (!result) {
    PyErr_Print();
    std::abort();
  }
  Py_DECREF(result);
  return 0;
}
