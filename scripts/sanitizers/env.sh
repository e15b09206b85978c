# Runtime options of the sanitizer builds (sourced by scripts/ci/10-sanitize.sh
# and scripts/fuzz.sh). Child processes (graspx run by the CLI tests, MPI
# ranks started by mpirun on this node) inherit them.
#  - detect_leaks=1: LeakSanitizer stays on; third-party leaks only are
#    suppressed (lsan.supp, each entry explained there).
#  - print_suppressions=0: the tests compare graspx's stderr; the list of
#    used suppressions would be printed there at every exit.
#  - halt_on_error / abort_on_error=0: the first report ends the process with
#    a non-zero exit code (the test fails, the report is in its output).
#  - bin/mpirun first on PATH: the MPI ranks unwind fully at malloc, so that
#    OpenMPI's leaks can be matched after it unloads its plugins (see there).
sanitizers_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export PATH="$sanitizers_dir/bin:$PATH"
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:detect_invalid_pointer_pairs=0:check_initialization_order=1:strict_init_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$sanitizers_dir/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
