# One place for the project's compiler flags: every target links swarm_flags.
add_library(swarm_flags INTERFACE)
target_compile_options(swarm_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports false maybe-uninitialized warnings inside std::variant<int, std::string> copies at -O2
# (GCC PR 105562 and relatives); the code paths are initialised, so the check only adds noise.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(swarm_flags INTERFACE -Wno-maybe-uninitialized)
endif()
if(SWARM_WERROR)
  target_compile_options(swarm_flags INTERFACE -Werror)
endif()
if(SWARM_SANITIZE)
  target_compile_options(swarm_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(swarm_flags INTERFACE -fsanitize=address,undefined)
endif()
