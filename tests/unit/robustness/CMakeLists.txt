# Robustness suites (docs/robustness.md): malformed scenes (tests/bad_scenes/*.yaml) and the
# stiff / extreme cases (dt around the stable limit, horizon, dx, the coupled beam's stiffness ratio,
# ice thickness, ship speed, contact stiffness).
floe_add_test(test_bad_scenes SOURCES test_bad_scenes.cpp ../orchestrator/helpers.cpp LIBS floe_orchestrator_core
              LABELS robustness)
target_include_directories(test_bad_scenes PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../orchestrator)
add_dependencies(test_bad_scenes floe floe-pd floe-fem floe-fem-implicit floe-hull)
floe_add_test(test_stiff SOURCES test_stiff.cpp ../orchestrator/helpers.cpp LIBS floe_orchestrator_core
              LABELS robustness)
target_include_directories(test_stiff PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../orchestrator)
add_dependencies(test_stiff floe floe-pd floe-fem floe-fem-implicit floe-hull)
