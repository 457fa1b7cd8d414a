floe_add_test(test_wire SOURCES test_wire.cpp LIBS floe_interfaces)
floe_add_test(test_cells SOURCES test_cells.cpp LIBS floe_interfaces)
floe_add_test(test_params SOURCES test_params.cpp LIBS floe_interfaces)
floe_add_test(test_checkpoint_entries SOURCES test_checkpoint_entries.cpp LIBS floe_interfaces floe_test_support)
floe_add_test(test_h5 SOURCES test_h5.cpp LIBS floe_interfaces floe_test_support)
floe_add_test(test_cell_grid SOURCES test_cell_grid.cpp LIBS floe_interfaces)
floe_add_test(test_vec3 SOURCES test_vec3.cpp LIBS floe_interfaces)
floe_add_test(test_mapping SOURCES test_mapping.cpp LIBS floe_orchestrator_core)
floe_add_test(test_messages SOURCES test_messages.cpp LIBS floe_orchestrator_core)
floe_add_test(test_results SOURCES test_results.cpp LIBS floe_orchestrator_core floe_test_support)
# The scene tests start processes: RUNS builds the executables first.
floe_add_test(test_scene SOURCES test_scene.cpp LIBS floe_orchestrator_core floe_test_support
              RUNS floe floe-oscillator TIMEOUT 300)
floe_add_test(test_oscillators SOURCES test_oscillators.cpp LIBS floe_orchestrator_core floe_oscillator_core floe_test_support
              RUNS floe floe-oscillator TIMEOUT 120)
floe_add_test(test_health SOURCES test_health.cpp LIBS floe_orchestrator_core floe_test_support
              RUNS floe floe-oscillator TIMEOUT 180)
floe_add_test(test_contract SOURCES test_contract.cpp LIBS floe_orchestrator_core floe_test_support
              RUNS ALL_MODULES TIMEOUT 120)
floe_add_test(test_restart SOURCES test_restart.cpp LIBS floe_orchestrator_core floe_test_support
              RUNS floe floe-oscillator TIMEOUT 180)
floe_add_test(test_curve SOURCES test_curve.cpp LIBS floe_orchestrator_core floe_test_support
              RUNS floe floe-oscillator TIMEOUT 180)
