# engine/slam: SLAM Post-process (seed 000 section 2.1): features, ICP on a voxel map, the
# two-step trajectory, loss detection, pose tree and outputs. Eigen only; JSON stays private.
find_package(nlohmann_json 3 REQUIRED)

traverse_engine_module(traverse_slam
  SOURCES
    SlamConfig.cpp
    VoxelMap.cpp
    Features.cpp
    Icp.cpp
    ImuTrack.cpp
    Levelling.cpp
    Evaluation.cpp
    SlamInput.cpp
    PacketSweeps.cpp
    RecoveryFilter.cpp
    Tracking.cpp
    Tracker.cpp
    TrackerRecovery.cpp
    Slam.cpp
    SlamOutput.cpp
    OutputFiles.cpp
    rover/SplitMerge.cpp
    rover/LineMap2d.cpp
    rover/PoseGraph2d.cpp
    rover/RoverInput.cpp
    rover/RoverExtrinsics.cpp
    rover/RoverSlam.cpp
    rover/RoverOutput.cpp
    pantilt/PlanarIcp.cpp
    pantilt/PanTiltInput.cpp
    pantilt/PanTilt.cpp
  DEPS traverse_core traverse_images traverse_filters
  PRIVATE_DEPS traverse_bag traverse_messages traverse_cloudio nlohmann_json::nlohmann_json
               traverse_recording
               traverse_sensors
               Threads::Threads)
