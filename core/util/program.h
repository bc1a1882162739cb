#pragma once
// How every program of brt ends: its work runs through run_program, which turns every
// failure into one line on stderr and an exit code, so that no exception escapes main
// (std::terminate: an abort and a core dump) and none escapes a worker thread (WorkerErrors
// brings those to the caller):
//   brt::Error            "PROGRAM: error: MESSAGE"                 exit 1 (bad input)
//   std::bad_alloc        "PROGRAM: error: out of memory (...)"     exit 1
//   other std::exception  "PROGRAM: internal error: MESSAGE"        exit 2
// For the tests that check this in the real programs, BRT_TEST_FAULT=error, exception,
// bad_alloc or worker throws that failure (worker: from inside a parallel loop) before the
// work starts.
#include <functional>

namespace brt {

int run_program(const char* program, const std::function<int()>& work);

}  // namespace brt
