# libFuzzer targets (configure with -DMPDQN_FUZZ=ON and clang; tools/fuzz.sh does). Each reads
# untrusted bytes the way a service or a user's file would reach the code, under ASan + UBSan.
function(mpdqn_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

mpdqn_fuzzer(fuzz_env_session mpdqn::env_session)
mpdqn_fuzzer(fuzz_episode_validation mpdqn::wire)
mpdqn_fuzzer(fuzz_config mpdqn::domains)
mpdqn_fuzzer(fuzz_domain_steps mpdqn::domains)
mpdqn_fuzzer(fuzz_hfo_rounding mpdqn::domains)
mpdqn_fuzzer(fuzz_learner_storage mpdqn::learner_storage)
if(MPDQN_FUZZ_LEARNER)
  mpdqn_fuzzer(fuzz_learner_submit mpdqn::learner_service)
  mpdqn_fuzzer(fuzz_actor_decoders mpdqn::actor mpdqn::policy_wire)
endif()

# Writes the seed corpora (corpus/<target>/) from valid requests, presets and domain defaults.
add_executable(make_fuzz_seeds make_fuzz_seeds.cc)
target_link_libraries(make_fuzz_seeds PRIVATE mpdqn::env_session mpdqn::wire)
