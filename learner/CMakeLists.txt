# learner/: replay memory, agents, LearnerCore, the single-process trainer, the learner service.
add_subdirectory(replay)
add_subdirectory(agents)
add_subdirectory(training)
add_subdirectory(single_process)
add_subdirectory(service)
