nbv_add_test(metrics_test SOURCES matching_test.cc chamfer_test.cc statistics_test.cc DEPS nbv_metrics)
