// LeakSanitizer hook for the sanitizer build (-DSFRSCC_SANITIZE=ON); inert otherwise.
//
// OSMesa keeps a framebuffer record per context and per bound buffer (allocated in
// OSMesaMakeCurrent) on a global list, and it has no call that frees one. LeakSanitizer reports
// those few hundred bytes at exit. Leaks are suppressed for frames in libOSMesa only, so
// detection stays on for our own code.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
