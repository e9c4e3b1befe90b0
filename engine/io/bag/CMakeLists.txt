# ROS bag v2.0 reading/writing with our own parser (see BagReader.hpp for why).
# bz2 and lz4 (frame API) are private dependencies: public headers are std only.
find_package(PkgConfig QUIET)
find_library(TRAVERSE_BZ2_LIBRARY NAMES bz2 REQUIRED)
find_path(TRAVERSE_BZ2_INCLUDE bzlib.h REQUIRED)
if(PkgConfig_FOUND)
  pkg_check_modules(TRAVERSE_LZ4 IMPORTED_TARGET liblz4)
endif()
if(TARGET PkgConfig::TRAVERSE_LZ4)
  set(traverse_lz4 PkgConfig::TRAVERSE_LZ4)
else()
  find_library(traverse_lz4 NAMES lz4 REQUIRED)
endif()

traverse_engine_module(traverse_bag
  SOURCES
    ByteSource.cpp
    BagRecord.cpp
    ChunkCodec.cpp
    BagReader.cpp
    BagScan.cpp
    BagWriter.cpp
    BagInfoFormat.cpp
    BagReindex.cpp
    BagClouds.cpp
  DEPS traverse_core traverse_messages
  PRIVATE_DEPS ${TRAVERSE_BZ2_LIBRARY} ${traverse_lz4})
target_include_directories(traverse_bag SYSTEM PRIVATE ${TRAVERSE_BZ2_INCLUDE})
