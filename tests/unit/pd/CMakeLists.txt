# Timeouts: about 3x the time of each under ctest -j2 on the shared 2-core machine (2026-12-16).
# The PMB bond law (bond_law.hpp) against formulas written out in the test.
floe_add_test(pd_bond_law SOURCES test_bond_law.cpp LIBS floe_pd_core LABELS pd TIMEOUT 60)
floe_add_test(pd_elastic SOURCES test_pd_elastic.cpp LIBS floe_pd_core LABELS pd TIMEOUT 180)
floe_add_test(pd_crack SOURCES test_pd_crack.cpp LIBS floe_pd_core LABELS pd TIMEOUT 300)
floe_add_test(pd_scene SOURCES test_pd_scene.cpp LIBS floe_test_support LABELS pd RUNS floe floe-pd TIMEOUT 120)
floe_add_test(pd_checkpoint SOURCES test_pd_checkpoint.cpp LIBS floe_pd_core floe_test_support LABELS pd TIMEOUT 180)
floe_add_test(pd_short_range SOURCES test_pd_short_range.cpp LIBS floe_pd_core LABELS pd TIMEOUT 240)
floe_add_test(pd_floes SOURCES test_pd_floes.cpp LIBS floe_pd_core floe_test_support LABELS pd RUNS floe floe-pd floe-hull TIMEOUT 300)
floe_add_test(pd_water SOURCES test_pd_water.cpp LIBS floe_pd_core LABELS pd TIMEOUT 180)
# The recorded fastest-particle speed (max_speed_m_per_s) against |v| written out.
floe_add_test(pd_max_speed SOURCES test_pd_max_speed.cpp LIBS floe_pd_core LABELS pd TIMEOUT 60)

# floe-pd against LAMMPS peri/pmb (issue 14, section 5): needs `lmp` on PATH (Debian's lammps).
floe_add_test(pd_lammps SOURCES test_lammps.cpp LIBS floe_pd_core LABELS pd TIMEOUT 300)

# precision: mixed (docs/performance.md): force error, plate tips, beam tip, thread count.
floe_add_test(pd_mixed SOURCES test_pd_mixed.cpp LIBS floe_pd_core floe_test_support LABELS pd RUNS floe floe-pd floe-fem TIMEOUT 180)
floe_add_test(pd_sheet_bending SOURCES test_pd_sheet_bending.cpp LIBS floe_pd_core LABELS pd TIMEOUT 120)

# contact.crushing_pressure: an inclined face crushing a block, against the statics written in the test.
floe_add_test(pd_crushing SOURCES test_pd_crushing.cpp LIBS floe_pd_core LABELS pd TIMEOUT 300)

# The point-triangle geometry of the hull contact (triangle_geometry.hpp) against geometry written out in the test.
floe_add_test(pd_triangle_geometry SOURCES test_triangle_geometry.cpp LIBS floe_pd_core LABELS pd TIMEOUT 60)
