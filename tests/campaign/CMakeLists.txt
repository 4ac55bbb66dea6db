lavender_test(plan_test SOURCES plan_test.cc DEPS lavender_campaign lavender_testing GTest::gmock)
lavender_test(batch_test SOURCES batch_test.cc DEPS lavender_campaign lavender_testing GTest::gmock)
lavender_test(worker_test SOURCES worker_test.cc DEPS lavender_campaign lavender_testing)
lavender_test(shard_test SOURCES shard_test.cc DEPS lavender_campaign lavender_testing GTest::gmock)
