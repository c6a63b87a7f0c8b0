# PPO: the actor-critic, GAE, the clipped loss, the trainer over vectorised environments, its
# checkpoints and the trained actor read back for deployment. The shared network ops come from
# estimator/nn/; no MuJoCo here.
file(GLOB_RECURSE RL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(set_rl STATIC ${RL_SOURCES})
target_include_directories(set_rl PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(set_rl PUBLIC set_estimator set_common Eigen3::Eigen)
target_compile_options(set_rl PRIVATE -O3 -march=x86-64-v2)
