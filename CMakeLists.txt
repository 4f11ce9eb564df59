# mpdqn — distributed actor–learner training for parameterised-action RL (MP-DQN).
# One folder = one library target with an mpdqn:: alias; see docs/architecture.md.
cmake_minimum_required(VERSION 3.20)
project(mpdqn LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MPDQN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MPDQN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# A clang build of the torch-free code with libFuzzer, ASan and UBSan, and only the fuzz
# targets of tests/fuzz (tools/fuzz.sh configures and runs it).
option(MPDQN_FUZZ "Build the libFuzzer targets only (clang, ASan + UBSan)" OFF)
# With MPDQN_FUZZ: also the learner's submission target (LibTorch code built with clang, ASan
# and UBSan, linked against the uninstrumented system LibTorch).
option(MPDQN_FUZZ_LEARNER "With MPDQN_FUZZ, also build fuzz_learner_submit and fuzz_actor_decoders (need LibTorch)" ON)
# The sanitizer lane: the torch-free code (common/, env_server/) and its unit, parity and
# service tests with ASan + UBSan (tools/sanitize.sh configures and runs it).
option(MPDQN_ASAN_LANE "Build the torch-free code and its tests with ASan + UBSan" OFF)
if(MPDQN_ASAN_LANE OR (MPDQN_FUZZ AND NOT MPDQN_FUZZ_LEARNER))
  set(MPDQN_TORCH_FREE ON)
else()
  set(MPDQN_TORCH_FREE OFF)
endif()

# ccache, with paths inside the checkout hashed relative to it (and __FILE__ written so), so
# that two clones of the same sources share cache entries (CI builds in a fresh clone).
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND};-E;env;CCACHE_BASEDIR=${PROJECT_SOURCE_DIR};${CCACHE_PROGRAM}")
  add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=)
endif()

# The domains must reproduce the reference bit for bit: no FMA contraction, no fast-math.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers -ffp-contract=off -fno-fast-math)
if(MPDQN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MPDQN_FUZZ needs clang (CXX=clang++; Debian's clang and libfuzzer-14-dev)")
  endif()
  set(MPDQN_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(-fsanitize=fuzzer-no-link ${MPDQN_SANITIZE} -g)
  add_link_options(${MPDQN_SANITIZE})
endif()
# MPDQN_LANE_SANITIZER=thread builds the same lane with ThreadSanitizer (tools/sanitize.sh --tsan).
set(MPDQN_LANE_SANITIZER "address" CACHE STRING "The sanitizer lane's sanitizer: address (+ UBSan) or thread")
if(MPDQN_ASAN_LANE AND MPDQN_LANE_SANITIZER STREQUAL "thread")
  add_compile_options(-fsanitize=thread -g -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(MPDQN_ASAN_LANE)
  set(MPDQN_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${MPDQN_SANITIZE} -g)
  add_link_options(${MPDQN_SANITIZE})
endif()

find_package(Threads REQUIRED)
find_package(absl REQUIRED)
find_package(spdlog REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
# LibTorch: Debian's libtorch-dev (CPU) unless MPDQN_TORCH_PREFIX (CMake or environment) names
# another, e.g. a CUDA build inside a pip torch: python3 -c 'import torch; print(torch.utils.cmake_prefix_path)'
if(NOT MPDQN_TORCH_FREE)
set(MPDQN_TORCH_PREFIX "$ENV{MPDQN_TORCH_PREFIX}" CACHE PATH "LibTorch prefix (empty: the system's)")
if(MPDQN_TORCH_PREFIX)
  list(PREPEND CMAKE_PREFIX_PATH "${MPDQN_TORCH_PREFIX}")
endif()
find_package(Torch REQUIRED)
message(STATUS "mpdqn: LibTorch ${Torch_VERSION} from ${Torch_DIR}")
# Every other library here (gRPC, protobuf, abseil, spdlog from Debian) uses the C++11 string
# ABI; a LibTorch built with the old one cannot share std::string with them in one binary.
if(TORCH_CXX_FLAGS MATCHES "_GLIBCXX_USE_CXX11_ABI=0")
  message(FATAL_ERROR
    "LibTorch at ${Torch_DIR} was built with -D_GLIBCXX_USE_CXX11_ABI=0, but Debian's gRPC, "
    "protobuf and abseil use the C++11 ABI. Use a cxx11-ABI LibTorch (the 'cxx11 ABI' LibTorch "
    "archive, or a pip torch for which torch.compiled_with_cxx11_abi() is True).")
endif()
endif()  # NOT MPDQN_TORCH_FREE

include(cmake/mpdqn_proto.cmake)

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(env_server)
if(MPDQN_FUZZ)
  if(MPDQN_FUZZ_LEARNER)
    add_subdirectory(actor)  # fuzz_actor_decoders
    add_subdirectory(learner)
  else()
    add_subdirectory(learner/storage)  # torch-free
  endif()
  add_subdirectory(tests/fuzz)
  return()
endif()
if(MPDQN_ASAN_LANE)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests/testing)
  add_subdirectory(tests/common)
  add_subdirectory(tests/domains)
  add_subdirectory(tests/env_server)
  return()
endif()
add_subdirectory(actor)
add_subdirectory(learner)
add_subdirectory(tools)

if(MPDQN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(python)
