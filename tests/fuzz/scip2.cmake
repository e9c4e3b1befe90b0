# Hokuyo SCIP 2.0 stream parser, seeded with the real URG-04LX session (seeds/scip2/README).
traverse_add_fuzzer(scip2
  SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/scip2_fuzz.cpp
  LIBS traverse_sensors
  SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/scip2/urg04lx_session.scip)
