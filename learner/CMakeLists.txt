# learner/: replay memory, agents (and, later, the learner service and binary).
add_subdirectory(replay)
add_subdirectory(agents)
add_subdirectory(training)
add_subdirectory(single_process)
add_subdirectory(service)
