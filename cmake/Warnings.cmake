# One place for the project's compiler flags: every target links swarm_flags.
add_library(swarm_flags INTERFACE)
target_compile_options(swarm_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports false maybe-uninitialized warnings inside std::variant<int, std::string> copies, and
# false -Wrestrict on std::string concatenation, at -O2/-O3 (GCC PRs 105562, 105329): noise, not bugs.
# It also reports a designated initializer that leaves members to their default member initializers
# as missing (GCC PR 96868), which is what naming the fields is for (Mission::Action and the like).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(swarm_flags INTERFACE -Wno-maybe-uninitialized -Wno-restrict -Wno-missing-field-initializers)
endif()
if(SWARM_WERROR)
  target_compile_options(swarm_flags INTERFACE -Werror)
endif()
# UBSan's alignment and null checks about double the compile time of the Eigen-heavy sources: left
# out. ASan still stops at a null dereference (SEGV with its stack), and x86 does not fault on
# misalignment; every other UBSan check stays.
if(SWARM_SANITIZE)
  target_compile_options(swarm_flags INTERFACE -fsanitize=address,undefined -fno-sanitize=alignment,null
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(swarm_flags INTERFACE -fsanitize=address,undefined)
endif()
if(SWARM_FUZZ)  # coverage for libFuzzer in everything; the fuzz targets link -fsanitize=fuzzer
  target_compile_options(swarm_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
