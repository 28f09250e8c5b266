# softdob::estimation: the nominal disturbance observers (eqs. 3, 11, 12), Cartesian force
# mapping, the quasi-static plant of eq. (2) for Theorem 1, and the softdob_estimate job.
softdob_add_library(estimation
  SOURCES
    cartesian_force.cc
    disturbance_observer.cc
    estimate_metrics.cc
    filter.cc
    gain.cc
    quasi_static_plant.cc
    segment_blocks.cc
  DEPS softdob::problems softdob::learning Ceres::ceres Eigen3::Eigen glog::glog)

softdob_add_tool(softdob_estimate tools/softdob_estimate.cc softdob::estimation)
