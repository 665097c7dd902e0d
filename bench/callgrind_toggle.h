// CALLGRIND_START/STOP_INSTRUMENTATION around the timed frames, so
// `valgrind --tool=callgrind --instr-atstart=no` counts only them; no-ops
// where valgrind's header is not installed.
#pragma once
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif
