/* LD_PRELOAD helper of interrupted_run_test.cpp: counts the rename(2) calls of a process
 * (rename, renameat, renameat2) and, at the N-th (VALVESIM_KILL_AT_RENAME=N), sends itself
 * the signal VALVESIM_KILL_SIGNAL (default 9) before the call, or after it when
 * VALVESIM_KILL_AFTER=1. With N = 0 it only counts, and prints the count at exit on stderr
 * ("renames: K"). The process under test is the real executable, unchanged. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static int g_calls = 0;

static int Setting(const char* name, int fallback) {
  const char* v = getenv(name);
  return v && *v ? atoi(v) : fallback;
}

static void Report(void) { fprintf(stderr, "renames: %d\n", g_calls); }

__attribute__((constructor)) static void Init(void) {
  if (Setting("VALVESIM_KILL_AT_RENAME", 0) == 0) atexit(Report);
}

static void Before(void) {
  ++g_calls;
  if (g_calls == Setting("VALVESIM_KILL_AT_RENAME", 0) && !Setting("VALVESIM_KILL_AFTER", 0)) {
    raise(Setting("VALVESIM_KILL_SIGNAL", SIGKILL));
  }
}

static int After(int rc) {
  if (g_calls == Setting("VALVESIM_KILL_AT_RENAME", 0) && Setting("VALVESIM_KILL_AFTER", 0)) {
    raise(Setting("VALVESIM_KILL_SIGNAL", SIGKILL));
  }
  return rc;
}

int rename(const char* from, const char* to) {
  static int (*real)(const char*, const char*);
  if (!real) real = (int (*)(const char*, const char*))dlsym(RTLD_NEXT, "rename");
  Before();
  return After(real(from, to));
}

int renameat(int from_dir, const char* from, int to_dir, const char* to) {
  static int (*real)(int, const char*, int, const char*);
  if (!real) real = (int (*)(int, const char*, int, const char*))dlsym(RTLD_NEXT, "renameat");
  Before();
  return After(real(from_dir, from, to_dir, to));
}

int renameat2(int from_dir, const char* from, int to_dir, const char* to, unsigned flags) {
  static int (*real)(int, const char*, int, const char*, unsigned);
  if (!real) {
    real = (int (*)(int, const char*, int, const char*, unsigned))dlsym(RTLD_NEXT, "renameat2");
  }
  Before();
  return After(real(from_dir, from, to_dir, to, flags));
}
