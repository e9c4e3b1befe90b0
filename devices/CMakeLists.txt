# devices/: transports, drivers and emulators for the rigs' sensors (DESIGN section 6).
# Plain POSIX sockets and termios serial lines on std::threads (no Qt needed so far), OpenCV's
# VideoCapture for the webcams (private to Webcam.cpp); packet decoding stays in
# engine/sensors so live and recorded bytes share it.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs videoio)
add_library(traverse_devices STATIC
  Socket.cpp
  Udp.cpp
  Vlp16Receiver.cpp
  Vlp16Scans.cpp
  Vlp16Emulator.cpp
  Tcp.cpp
  HokuyoEmulator.cpp
  HokuyoDriver.cpp
  SerialPort.cpp
  Pty.cpp
  RplidarEmulator.cpp
  RplidarDriver.cpp
  PanTiltEmulator.cpp
  PanTiltDriver.cpp
  recorder/SessionBag.cpp
  recorder/Vlp16Session.cpp
  recorder/HokuyoSession.cpp
  recorder/RplidarSession.cpp
  recorder/PanTiltSession.cpp
  Webcam.cpp
  WebcamVideo.cpp
  WebcamStream.cpp
  recorder/WebcamSession.cpp
  Recorder.cpp
  RigFile.cpp)
target_include_directories(traverse_devices PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(traverse_devices PUBLIC traverse_bag traverse_messages traverse_sensors traverse_recording
  Threads::Threads PRIVATE traverse_images nlohmann_json::nlohmann_json ${OpenCV_LIBS})
traverse_warnings(traverse_devices)
