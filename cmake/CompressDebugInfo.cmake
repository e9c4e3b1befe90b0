# Every test and bench executable links the static engine libraries with their debug
# information: ~370 MB apiece, 98 % of it DWARF, ~12 GB for the suite. Compressed with zstd
# at link time they take under a third of that (~2 s of CPU per executable, no recompile);
# gdb, addr2line and perf read the compressed sections as they are. Only the default
# RelWithDebInfo build: the sanitized Debug builds keep plain DWARF for their symbolizer.
if(CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
  include(CheckLinkerFlag)
  check_linker_flag(CXX "LINKER:--compress-debug-sections=zstd" TRAVERSE_LINKER_ZSTD_DEBUG)
  if(TRAVERSE_LINKER_ZSTD_DEBUG)
    add_link_options("LINKER:--compress-debug-sections=zstd")
  endif()
endif()
