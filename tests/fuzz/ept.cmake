# EPT (Entwine Point Tile): ept.json + hierarchy + binary tile in one input. Seeds: a tile of
# the writer's layout and a foreign one, written from the spec (seeds/ept/README).
traverse_add_fuzzer(ept
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/ept_fuzz.cpp
  LIBS traverse_octree
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/ept)
