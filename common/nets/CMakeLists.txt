# mpdqn::dense — torch-free forward/backward kernels over float buffers and BLAS sgemm (the
# system BLAS: OpenBLAS via Debian's libblas.so.3 alternative when libopenblas0 is installed).
set(BLA_VENDOR Generic)
find_package(BLAS REQUIRED)
find_path(MPDQN_CBLAS_INCLUDE_DIR cblas.h PATH_SUFFIXES ${CMAKE_LIBRARY_ARCHITECTURE} REQUIRED)
add_library(mpdqn_dense STATIC dense.cc)
# No FP traps are ever enabled, so let the compiler vectorise the conditional products of the
# activation loops (values are unchanged: this allows no reassociation or contraction).
target_compile_options(mpdqn_dense PRIVATE -fno-trapping-math)
add_library(mpdqn::dense ALIAS mpdqn_dense)
target_link_libraries(mpdqn_dense PUBLIC mpdqn::common PRIVATE BLAS::BLAS)
target_include_directories(mpdqn_dense SYSTEM PRIVATE ${MPDQN_CBLAS_INCLUDE_DIR})

# mpdqn::network_config — NetworkConfig, the algorithm names and bounds, NamedTensor, a domain
# spec's parameter blocks: what describes networks and weights, torch-free (the gRPC edges and
# common/wire use it).
add_library(mpdqn_network_config STATIC network_config.cc)
add_library(mpdqn::network_config ALIAS mpdqn_network_config)
target_link_libraries(mpdqn_network_config PUBLIC mpdqn::common mpdqn::proto)

# mpdqn::nets — the torch models both actors and the learner need. The only LibTorch code
# outside learner/.
add_library(mpdqn_nets STATIC mlp.cc q_network.cc ddpg_nets.cc policy.cc network_options.cc flat_parameters.cc runtime.cc)
add_library(mpdqn::nets ALIAS mpdqn_nets)
target_link_libraries(mpdqn_nets PUBLIC mpdqn::common mpdqn::network_config mpdqn::dense ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
target_include_directories(mpdqn_nets SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
