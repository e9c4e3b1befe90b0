# engine/sensors: Velodyne packet decoding, pcap capture files, calibration tables.
traverse_engine_module(traverse_sensors
  SOURCES
    VelodyneCalibration.cpp
    Vlp16Decoder.cpp
    Vlp16Encoder.cpp
    VelodynePosition.cpp
    VelodyneClock.cpp
    Scip2.cpp
    Rplidar.cpp
    PanTilt.cpp
    PcapReader.cpp
    PcapWriter.cpp
    VelodynePcap.cpp
    PcapInfo.cpp
  DEPS traverse_core Eigen3::Eigen)
