floe_add_test(pd_elastic SOURCES test_pd_elastic.cpp LIBS floe_pd_core LABELS pd)
floe_add_test(pd_crack SOURCES test_pd_crack.cpp LIBS floe_pd_core LABELS pd)
floe_add_test(pd_scene SOURCES test_pd_scene.cpp LABELS pd)
floe_add_test(pd_checkpoint SOURCES test_pd_checkpoint.cpp LIBS floe_pd_core LABELS pd)
