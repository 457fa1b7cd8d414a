# Record and replay of the coupled PD-FEM beam (issue 5: each module alone), and restarts of
# the physics modules from checkpoints (issue 7).
floe_add_test(test_replay SOURCES test_replay.cpp ${CMAKE_SOURCE_DIR}/tests/unit/orchestrator/helpers.cpp
              LIBS floe_orchestrator_core)
target_include_directories(test_replay PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/orchestrator)
add_dependencies(test_replay floe floe-pd floe-fem floe-fem-implicit)
floe_add_test(test_restart_scenes SOURCES test_restart_scenes.cpp ${CMAKE_SOURCE_DIR}/tests/unit/orchestrator/helpers.cpp
              LIBS floe_orchestrator_core)
target_include_directories(test_restart_scenes PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/orchestrator)
add_dependencies(test_restart_scenes floe floe-pd floe-hull floe-fem floe-fem-implicit)
