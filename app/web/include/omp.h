// The browser build has no threads (SharedArrayBuffer needs headers a plain static host does
// not send): OpenMP is off, its pragmas ignored, and its few calls answer for one thread.
#pragma once
inline int omp_get_max_threads() { return 1; }
inline int omp_get_thread_num() { return 0; }
inline int omp_get_num_threads() { return 1; }
