softdob_add_test(estimation_observer_test SOURCES observer_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_allocation_test SOURCES allocation_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_cartesian_force_test SOURCES cartesian_force_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_theorem2_test SOURCES theorem2_test.cc DEPS softdob::estimation)
