# The floating ice sheet with the FEM far field at rest (issue 6 item 3; docs/floating.md).
floe_add_test(test_floating SOURCES test_floating.cpp ${CMAKE_SOURCE_DIR}/tests/unit/orchestrator/helpers.cpp
              LIBS floe_orchestrator_core LABELS floating)
target_include_directories(test_floating PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/orchestrator)
add_dependencies(test_floating floe floe-pd floe-fem)
