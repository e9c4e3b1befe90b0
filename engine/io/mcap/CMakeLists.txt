# engine/io/mcap: MCAP files (the rosbag2 default storage): reader and writer.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(TRAVERSE_ZSTD IMPORTED_TARGET libzstd)
endif()
if(TARGET PkgConfig::TRAVERSE_ZSTD)
  set(traverse_zstd PkgConfig::TRAVERSE_ZSTD)
else()
  find_library(traverse_zstd NAMES zstd REQUIRED)
endif()
traverse_engine_module(traverse_mcap
  SOURCES
    McapCodec.cpp
    McapReader.cpp
    McapWriter.cpp
  DEPS traverse_core
  PRIVATE_DEPS traverse_bag ${traverse_zstd})
