# Warnings for Traverse's own targets only (third-party headers are included as SYSTEM).
function(traverse_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor
      -Wcast-align -Woverloaded-virtual -Wno-unused-parameter>)
endfunction()
