# Per-target warnings and the optional sanitizer and fuzzer builds (no global flags).
function(iceload_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(CMAKE_POSITION_INDEPENDENT_CODE)
    # Position-independent for the Python module (python/), optimised as an executable's code:
    # nothing of iceload is interposed from another library.
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  if(ICELOAD_SANITIZE)
    target_compile_options(${target} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
  if(ICELOAD_BUILD_FUZZERS)
    # libFuzzer's coverage in every module, under the same sanitizers; the fuzz targets link
    # -fsanitize=fuzzer (tests/fuzz)
    target_compile_options(${target} PUBLIC -fsanitize=fuzzer-no-link,address,undefined
      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()
