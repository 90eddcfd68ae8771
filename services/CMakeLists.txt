add_subdirectory(swarmctl)
