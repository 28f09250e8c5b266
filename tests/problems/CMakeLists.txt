softdob_add_test(problems_kinematics_test SOURCES kinematics_test.cc DEPS softdob::problems)
softdob_add_test(problems_dynamics_test SOURCES dynamics_test.cc DEPS softdob::problems)
softdob_add_test(problems_simulator_test SOURCES simulator_test.cc DEPS softdob::problems)
