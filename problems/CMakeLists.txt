softdob_add_library(problems
  SOURCES errors.cc csv_table.cc robot_model.cc kinematics.cc dynamics.cc
          contact.cc simulator.cc scenarios.cc model_io.cc gnuplot.cc statics.cc inverse_map.cc signals.cc twin.cc tool_main.cc motion_log.cc mujoco_twin.cc mujoco_protocol.cc
          mocap_import.cc motive_csv.cc mocap_text.cc
  DEPS Eigen3::Eigen Ceres::ceres gflags glog::glog yaml-cpp nlohmann_json::nlohmann_json Threads::Threads
       SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsoldense_shared
       SUNDIALS::sunmatrixdense_shared
       mujoco::mujoco)
softdob_add_tool(softdob_simulate tools/softdob_simulate.cc softdob::problems)
softdob_add_tool(softdob_inspect tools/softdob_inspect.cc softdob::problems)
if(SOFTDOB_UNTESTED_TOOLS)
  softdob_add_tool(softdob_mujoco_twin tools/softdob_mujoco_twin.cc softdob::problems)
endif()
softdob_add_tool(softdob_frames tools/softdob_frames.cc softdob::problems)
