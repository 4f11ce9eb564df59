# Four hosts in network namespaces with TLS, mutual TLS and a token (root and `ip netns`; it
# reports SKIPPED elsewhere). Label: multihost.
add_test(NAME multihost.TrainsAcrossHostsThroughALinkCutWithMutualTls
         COMMAND ${PROJECT_SOURCE_DIR}/tests/multihost/multihost_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(multihost.TrainsAcrossHostsThroughALinkCutWithMutualTls PROPERTIES
                     LABELS multihost SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
