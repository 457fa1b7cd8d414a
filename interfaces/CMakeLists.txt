# floe_interfaces: the module contract, the wire format, the shared runner and field output.
add_library(floe_interfaces STATIC
  src/cells.cpp src/wire.cpp src/channel.cpp src/params.cpp src/module.cpp src/runner.cpp src/output.cpp src/json.cpp
  src/checkpoint.cpp src/energy_guard.cpp src/curve.cpp src/h5.cpp)
target_include_directories(floe_interfaces PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(floe_interfaces PUBLIC cppzmq PkgConfig::ZMQ yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen ${HDF5_C_LIBRARIES} Threads::Threads
                      PRIVATE fmt::fmt)
