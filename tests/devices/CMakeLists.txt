# devices/: the VLP-16, Hokuyo, RPLidar and pan-tilt emulators, the webcams (video files of a
# simulated walk's cameras) and the recorder over 127.0.0.1 and
# pseudo-terminals (issue 12). Streams run at
# real rate, so every test has a timeout well above its run time (~20-60 s). They run alone
# (RUN_SERIAL): their fault tests time reconnections against the 2 s bound, and a SLAM test
# beside them on a 2-core machine once starved the RPLidar driver past it.
# The recording + session IMU helper, also used by tests/bench/devices (bench_record).
add_library(traverse_devices_testkit STATIC SessionImu.cpp)
target_include_directories(traverse_devices_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(traverse_devices_testkit PUBLIC traverse_devices traverse_bag)
traverse_warnings(traverse_devices_testkit)

add_executable(devices_tests RecordVlp16Test.cpp KillRecorderTest.cpp RecordHokuyoTest.cpp RecordRplidarTest.cpp
  RecordPanTiltTest.cpp RecordWebcamTest.cpp RecorderTapsTest.cpp UdpBindTest.cpp RecorderPauseTest.cpp RecordRigTest.cpp EmulatorLoopTest.cpp
  Loopback.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(devices_tests PRIVATE traverse_devices traverse_devices_testkit traverse_slam traverse_images traverse_testsim
  traverse_testsupport nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(devices_tests PRIVATE TRAVERSE_EXE="$<TARGET_FILE:traverse>")
add_dependencies(devices_tests traverse)
traverse_warnings(devices_tests)
gtest_discover_tests(devices_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "devices" TIMEOUT 300 RUN_SERIAL TRUE
             ENVIRONMENT "TRAVERSE_SHARED_DATA=${TRAVERSE_SHARED_DATA};QT_QPA_PLATFORM=offscreen")
