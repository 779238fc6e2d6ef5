# examples/: the soccer simulator (library tacit_soccer + the tacit-sim tool) and the paper's
# experiment. See docs/simulator.md.
add_subdirectory(soccer)
