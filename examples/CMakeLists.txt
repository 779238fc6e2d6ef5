# examples/: the soccer simulator (library tacit_soccer + the tacit-sim tool) and the paper's
# experiment. See docs/simulator.md.
add_subdirectory(soccer)
# examples/live: the simulator in real time for a team of tacitd processes (tacit team-up).
add_subdirectory(live)
