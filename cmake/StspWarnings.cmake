# Flags are attached to targets through this interface library, never globally.
add_library(stsp_warnings INTERFACE)
target_compile_options(stsp_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>)

add_library(stsp_sanitize INTERFACE)
if(STSP_SANITIZE)
  target_compile_options(stsp_sanitize INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(stsp_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# Fuzzing: the library is instrumented for libFuzzer's coverage and built with
# the address and undefined-behaviour sanitizers; the targets link libFuzzer.
if(STSP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "STSP_FUZZ needs clang's libFuzzer: configure with "
                        "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  target_compile_options(stsp_sanitize INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(stsp_sanitize INTERFACE -fsanitize=address,undefined)
endif()
