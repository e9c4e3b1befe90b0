# Use ccache when present. CCACHE_BASEDIR is set by the entry scripts to the clone's root so
# that a fresh clone in another folder still hits the cache (paths are rewritten relative).
find_program(TRAVERSE_CCACHE ccache)
if(TRAVERSE_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${TRAVERSE_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TRAVERSE_CCACHE})
endif()
