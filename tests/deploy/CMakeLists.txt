# The Kubernetes manifests hang together (kubectl kustomize; reports SKIPPED without kubectl).
add_test(NAME deploy.KustomizationRendersAndIsConsistent
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/deploy/k8s_test.py ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.KustomizationRendersAndIsConsistent PROPERTIES
                     LABELS k8s SKIP_RETURN_CODE 77 TIMEOUT 120)
