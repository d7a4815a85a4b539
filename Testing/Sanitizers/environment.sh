# The sanitizers' settings for a build made with ZOO_ENABLE_SANITIZERS (build-asan), sourced by
# Module/Scripts/test.sh and Testing/Fuzz/run.sh, and by hand before running its tests:
#   source Testing/Sanitizers/environment.sh && (cd build-asan && ctest)
# Leaks are detected (Mesa's suppressed by name, lsan.supp); the first error of any kind aborts,
# so that a test meeting one fails. Stacks are unwound the fast way (frame pointers): the slow
# unwinder deadlocks inside llvmpipe's shader compiler (libgcc's _Unwind_Find_FDE re-entered
# through malloc).
zoo_sanitizers_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export ASAN_OPTIONS=detect_leaks=1:verify_asan_link_order=0:abort_on_error=1
export LSAN_OPTIONS=suppressions=$zoo_sanitizers_dir/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Debian's llvm-14 names its symbolizer with the version (setup-sanitizers.sh installs it).
if [ -x /usr/bin/llvm-symbolizer-14 ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/bin/llvm-symbolizer-14
fi
unset zoo_sanitizers_dir
