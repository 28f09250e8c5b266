# softdob_reproduce: the paper's claims, one registered group per .cc (claims.h).
# Later issues add their claims_*.cc files here.
add_executable(softdob_reproduce
  reproduce_main.cc
  claims.cc
  claims_observers.cc
  claims_tuning.cc
  claims_twin.cc
  claims_detect.cc)  # issue 8: detection, covariance (NEES), localisation
target_compile_options(softdob_reproduce PRIVATE ${SOFTDOB_WARNINGS})
target_link_libraries(softdob_reproduce PRIVATE softdob::estimation gflags glog::glog
                      nlohmann_json::nlohmann_json Threads::Threads)
# Issue 7: tune.* claims (NLopt through softdob::estimation_tuning).
target_link_libraries(softdob_reproduce PRIVATE softdob::estimation_tuning)
# Issue 6: ident.* and twin.*_identified claims (softdob::identification).
target_link_libraries(softdob_reproduce PRIVATE softdob::identification)
