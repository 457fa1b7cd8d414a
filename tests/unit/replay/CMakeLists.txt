# Record and replay of the coupled PD-FEM beam (issue 5: each module alone), and restarts of
# the physics modules from checkpoints (issue 7), including the field files after two restarts.
floe_add_test(test_replay SOURCES test_replay.cpp LIBS floe_orchestrator_core floe_test_support
              RUNS floe floe-pd floe-fem floe-fem-implicit floe-hull TIMEOUT 300)
floe_add_test(test_restart_scenes SOURCES test_restart_scenes.cpp LIBS floe_orchestrator_core floe_test_support
              RUNS ALL_MODULES TIMEOUT 300)
