add_subdirectory(domains)
