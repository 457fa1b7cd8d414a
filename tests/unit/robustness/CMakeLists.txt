# Robustness suites (docs/robustness.md): malformed scenes (tests/bad_scenes/*.yaml) and the
# stiff / extreme cases (dt around the stable limit, horizon, dx, the coupled beam's stiffness ratio,
# ice thickness, ship speed, contact stiffness).
floe_add_test(test_bad_scenes SOURCES test_bad_scenes.cpp LIBS floe_orchestrator_core floe_test_support
              LABELS robustness RUNS ALL_MODULES TIMEOUT 360)
floe_add_test(test_stiff SOURCES test_stiff.cpp LIBS floe_orchestrator_core floe_test_support
              LABELS robustness RUNS floe floe-pd floe-fem floe-fem-implicit floe-hull TIMEOUT 400)
# Faults during a run (issue 17): health.retries (oscillator and PD modules killed, stopped or crashing at a fixed
# step, hanging), SIGUSR1 checkpoints, results.h5 read while floe writes it, ulimit -f.
floe_add_test(test_faults SOURCES test_faults.cpp LIBS floe_test_support
              LABELS robustness RUNS floe floe-oscillator floe-pd floe-hull TIMEOUT 400)
