softdob_add_library(identification
  SOURCES ident_log.cc parametrisation.cc priors.cc residuals.cc shooting.cc shooting_full.cc uncertainty.cc identify.cc identify_settings.cc consistency.cc
  DEPS softdob::problems Ceres::ceres glog::glog Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp)
softdob_add_tool(softdob_identify tools/softdob_identify.cc softdob::identification yaml-cpp)
