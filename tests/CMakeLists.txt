include(GoogleTest)
add_subdirectory(domains)
