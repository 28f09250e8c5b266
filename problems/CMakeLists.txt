softdob_add_library(problems
  SOURCES errors.cc csv_table.cc robot_model.cc kinematics.cc dynamics.cc
  DEPS Eigen3::Eigen Ceres::ceres glog::glog yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
