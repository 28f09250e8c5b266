# softdob::estimation: the nominal disturbance observers (eqs. 3, 11, 12), the learned
# observer (eq. 14) and Algorithm 1, Cartesian force mapping, contact detection and
# localisation with the estimate's covariance (issue 8), the paper's protocol on the
# digital twin, the quasi-static plant of eq. (2) for Theorem 1, and the softdob_estimate job.
softdob_add_library(estimation
  SOURCES
    algorithm1.cc
    cartesian_force.cc
    change_test.cc
    sensitivity.cc
    contact_detector.cc
    contact_inference.cc
    contact_load.cc
    disturbance_observer.cc
    estimate_covariance.cc
    estimate_metrics.cc
    estimator.cc
    estimator_io.cc
    estimator_settings.cc
    internal/estimate_html.cc
    internal/estimate_plots.cc
    internal/estimate_report.cc
    evaluation.cc
    filter.cc
    gain.cc
    gain_schedule.cc
    gains_io.cc
    input_scales.cc
    learned_observer.cc
    momentum_observer.cc
    localisation.cc
    quasi_static_plant.cc
    segment_blocks.cc
    theorem3_monte_carlo.cc
    twin_scenarios.cc
    twin_training.cc
  DEPS softdob::problems softdob::learning Ceres::ceres Eigen3::Eigen glog::glog
       nlohmann_json::nlohmann_json)

softdob_add_tool(softdob_estimate tools/softdob_estimate.cc softdob::estimation)
# Algorithm 1 over a twin/training log: writes the GP of Psi_hat (issue 5). Separate from
# learning/tools/softdob_learn (the generic GP job).
softdob_add_tool(softdob_learn_psi tools/softdob_learn_psi.cc softdob::estimation)

# Gain-schedule tuning with NLopt (issue 7): a separate, uninstalled library so that the
# installed softdob::estimation does not depend on NLopt (Debian: libnlopt-cxx-dev).
find_package(NLopt CONFIG REQUIRED PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx
             NO_DEFAULT_PATH)
add_library(softdob_estimation_tuning tuning.cc)
add_library(softdob::estimation_tuning ALIAS softdob_estimation_tuning)
target_compile_options(softdob_estimation_tuning PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(softdob_estimation_tuning PUBLIC softdob::estimation
                      PRIVATE NLopt::nlopt_cxx nlohmann_json::nlohmann_json Threads::Threads)
softdob_add_tool(softdob_tune tools/softdob_tune.cc softdob::estimation_tuning
                 nlohmann_json::nlohmann_json)
# The digital twin through the paper's protocol, as lab-style logs (the demo's data).
softdob_add_tool(softdob_twin tools/softdob_twin.cc softdob::estimation nlohmann_json::nlohmann_json)
