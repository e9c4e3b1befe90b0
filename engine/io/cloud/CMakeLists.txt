# engine/io/cloud: point-cloud files (PLY, PCD, LAS, XYZ) — reading, streaming, writing.
traverse_engine_module(traverse_cloudio
  SOURCES
    CloudFile.cpp
    CloudWriter.cpp
    Describe.cpp
    internal/ByteIo.cpp
    internal/Fields.cpp
    internal/LasReader.cpp
    internal/LasWriter.cpp
    internal/Lzf.cpp
    internal/PcdReader.cpp
    internal/PlyReader.cpp
    internal/TextWriters.cpp
    internal/XyzReader.cpp
  DEPS traverse_core)
